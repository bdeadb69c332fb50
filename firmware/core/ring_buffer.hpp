#pragma once
// Fixed-capacity FIFO ring buffer that never allocates (single thread; the cross-thread queue lives where the
// thread does). T must be default-constructible and copy-assignable: slots are plain array elements.
//
// Two explicit overflow policies: push() refuses when full and returns false; push_overwrite() drops the
// oldest element and returns true when it had to.

#include <array>
#include <cstddef>
#include <optional>

namespace robogame::core {

template <typename T, std::size_t N>
class RingBuffer {
  static_assert(N > 0, "a RingBuffer needs a capacity");

 public:
  static constexpr std::size_t kCapacity = N;

  std::size_t size() const { return size_; }
  static constexpr std::size_t capacity() { return N; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == N; }

  // Returns true when stored, false (buffer unchanged) when full.
  [[nodiscard]] bool push(const T& value) {
    if (full()) {
      return false;
    }
    slots_[(head_ + size_) % N] = value;
    ++size_;
    return true;
  }

  // Stores value, dropping the oldest element when full. Returns true when an element was dropped.
  bool push_overwrite(const T& value) {
    if (full()) {
      slots_[head_] = value;
      head_ = (head_ + 1) % N;
      return true;
    }
    slots_[(head_ + size_) % N] = value;
    ++size_;
    return false;
  }

  // Removes and returns the oldest element; empty optional when the buffer is empty.
  std::optional<T> pop() {
    if (empty()) {
      return std::nullopt;
    }
    T value = slots_[head_];
    head_ = (head_ + 1) % N;
    --size_;
    return value;
  }

  // i = 0 is the oldest element. Unchecked: i must be below size().
  const T& operator[](std::size_t i) const { return slots_[(head_ + i) % N]; }
  T& operator[](std::size_t i) { return slots_[(head_ + i) % N]; }
  const T& oldest() const { return slots_[head_]; }
  const T& newest() const { return slots_[(head_ + size_ - 1) % N]; }

  void clear() {
    head_ = 0;
    size_ = 0;
  }

 private:
  std::array<T, N> slots_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace robogame::core
