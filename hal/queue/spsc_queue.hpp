#pragma once
// The project's one single-producer single-consumer queue (the store's events, the CAN log's frames):
// boost::lockfree::spsc_queue with its capacity fixed at compile time, so the slots live inside the object
// and a push never allocates; Boost keeps the producer's and the consumer's index on separate cache lines.
// Added here: counts of what was pushed and popped (the store waits until its writer caught up) and a
// wake-up, so a consumer sleeps until there is something to do instead of polling.
//
// Producer: push() refuses (returns false, queue unchanged) when full; then notify_consumer() once after a
// batch. notify_consumer() is a futex wake only when the consumer sleeps, otherwise one atomic increment.
// Consumer: token = wake_token(); drain with pop(); wait(token) returns at once if anything was notified
// since the token was taken, so no wake-up is lost between the last pop and the wait.

#include <boost/lockfree/spsc_queue.hpp>

#include <atomic>
#include <cstddef>
#include <cstdint>

namespace robogame::hal {

template <typename T, std::size_t N>
class SpscQueue {
  static_assert(N > 0, "a queue needs a capacity");

 public:
  static constexpr std::size_t kCapacity = N;

  // Producer side. Returns how many more elements push() would accept now (the consumer may free more).
  std::size_t free_slots() const { return ring_.write_available(); }

  // Producer side. Returns true when stored, false (queue unchanged) when full.
  bool push(const T& value) {
    if (!ring_.push(value)) {
      return false;
    }
    pushed_.store(pushed_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
    return true;
  }

  // Producer side (or whoever stops the consumer): wakes a consumer sleeping in wait().
  void notify_consumer() {
    wake_.fetch_add(1, std::memory_order_release);
    wake_.notify_one();
  }

  // Consumer side. Returns true and copies the oldest element into `out`, or false when empty.
  bool pop(T& out) {
    if (!ring_.pop(out)) {
      return false;
    }
    popped_.store(popped_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
    return true;
  }

  // Consumer side: the token to pass to wait(), taken before draining.
  std::uint32_t wake_token() const { return wake_.load(std::memory_order_acquire); }
  // Consumer side: sleeps until notify_consumer() was called after `token` was taken.
  void wait(std::uint32_t token) const { wake_.wait(token, std::memory_order_acquire); }

  // Either side. Elements pushed and popped since construction.
  std::uint64_t pushed() const { return pushed_.load(std::memory_order_acquire); }
  std::uint64_t popped() const { return popped_.load(std::memory_order_acquire); }

 private:
  boost::lockfree::spsc_queue<T, boost::lockfree::capacity<N>> ring_;
  alignas(64) std::atomic<std::uint64_t> pushed_{0};  // written by the producer only
  alignas(64) std::atomic<std::uint64_t> popped_{0};  // written by the consumer only
  alignas(64) std::atomic<std::uint32_t> wake_{0};
};

}  // namespace robogame::hal
