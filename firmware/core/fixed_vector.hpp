#pragma once
// Fixed-capacity vector that never allocates. Functions take IFixedVector<T>& so that they are not
// templated on the capacity; FixedVector<T, N> owns the storage.
//
// Overflow policy, chosen once for the whole project: push_back/emplace_back on a full vector return false
// and leave the vector unchanged (still valid); the caller counts and reports it. Nothing throws.

#include <cstddef>
#include <memory>
#include <new>
#include <span>
#include <type_traits>
#include <utility>

namespace robogame::core {

template <typename T>
class IFixedVector {
 public:
  using value_type = T;
  using iterator = T*;
  using const_iterator = const T*;

  IFixedVector(const IFixedVector&) = delete;
  IFixedVector& operator=(const IFixedVector& other) {
    if (this != &other) {
      assign(other.begin(), other.end());
    }
    return *this;
  }

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == capacity_; }

  T* data() { return data_; }
  const T* data() const { return data_; }
  T* begin() { return data_; }
  T* end() { return data_ + size_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }
  // Unchecked, as std::vector's: the index must be below size().
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  T& front() { return data_[0]; }
  T& back() { return data_[size_ - 1]; }
  const T& front() const { return data_[0]; }
  const T& back() const { return data_[size_ - 1]; }
  std::span<T> span() { return {data_, size_}; }
  std::span<const T> span() const { return {data_, size_}; }

  // Returns true when the element was added, false (vector unchanged) when full.
  [[nodiscard]] bool push_back(const T& value) { return emplace_back(value); }
  [[nodiscard]] bool push_back(T&& value) { return emplace_back(std::move(value)); }

  template <typename... Args>
  [[nodiscard]] bool emplace_back(Args&&... args) {
    if (full()) {
      return false;
    }
    std::construct_at(data_ + size_, std::forward<Args>(args)...);
    ++size_;
    return true;
  }

  void pop_back() {
    if (size_ > 0) {
      --size_;
      std::destroy_at(data_ + size_);
    }
  }

  void clear() {
    std::destroy(data_, data_ + size_);
    size_ = 0;
  }

  // Removes element i by moving the last one into its place (order not kept, O(1)).
  void swap_remove(std::size_t i) {
    if (i >= size_) {
      return;
    }
    if (i != size_ - 1) {
      data_[i] = std::move(data_[size_ - 1]);
    }
    pop_back();
  }

  // Copies [first, last) in; returns false (and keeps the first capacity() elements) when it does not fit.
  template <typename It>
  bool assign(It first, It last) {
    clear();
    for (; first != last; ++first) {
      if (!emplace_back(*first)) {
        return false;
      }
    }
    return true;
  }

 protected:
  IFixedVector(T* data, std::size_t capacity) : data_(data), capacity_(capacity) {}
  ~IFixedVector() = default;

 private:
  T* data_;
  std::size_t capacity_;
  std::size_t size_ = 0;
};

template <typename T, std::size_t N>
class FixedVector : public IFixedVector<T> {
  static_assert(N > 0, "a FixedVector needs a capacity");

 public:
  FixedVector() : IFixedVector<T>(storage(), N) {}
  FixedVector(const FixedVector& other) : IFixedVector<T>(storage(), N) {
    this->assign(other.begin(), other.end());
  }
  FixedVector& operator=(const FixedVector& other) {
    IFixedVector<T>::operator=(other);
    return *this;
  }
  ~FixedVector() { this->clear(); }

  static constexpr std::size_t kCapacity = N;

 private:
  T* storage() { return std::launder(reinterpret_cast<T*>(bytes_)); }
  alignas(T) std::byte bytes_[N * sizeof(T)];
};

}  // namespace robogame::core
