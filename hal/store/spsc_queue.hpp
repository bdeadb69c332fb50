#pragma once
// Fixed-capacity single-producer single-consumer queue. The producer never blocks and never allocates: a push
// into a full queue is refused (the caller counts it). Slots are plain array elements, copied in and out.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace robogame::store {

template <typename T, std::size_t N>
class SpscQueue {
  static_assert(N > 0, "a queue needs a capacity");

 public:
  static constexpr std::size_t kCapacity = N;

  // Producer side. Returns how many more elements push() would accept now (the consumer may free more).
  std::size_t free_slots() const {
    return N - static_cast<std::size_t>(tail_.load(std::memory_order_relaxed) -
                                        head_.load(std::memory_order_acquire));
  }

  // Producer side. Returns true when stored, false (queue unchanged) when full.
  bool push(const T& value) {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_.load(std::memory_order_acquire) >= N) {
      return false;
    }
    slots_[tail % N] = value;
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Consumer side. Returns true and copies the oldest element into `out`, or false when empty.
  bool pop(T& out) {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) {
      return false;
    }
    out = slots_[head % N];
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Either side. Elements pushed and popped since construction.
  std::uint64_t pushed() const { return tail_.load(std::memory_order_acquire); }
  std::uint64_t popped() const { return head_.load(std::memory_order_acquire); }

 private:
  std::array<T, N> slots_{};
  alignas(64) std::atomic<std::uint64_t> head_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};
};

}  // namespace robogame::store
