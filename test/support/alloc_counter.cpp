#include "test/support/alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<std::size_t> g_allocations{0};
thread_local std::size_t t_allocations = 0;
thread_local std::size_t t_deallocations = 0;

void* counted_alloc(std::size_t size, std::size_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  ++t_allocations;
  if (size == 0) {
    size = 1;
  }
  void* p = nullptr;
  if (align <= alignof(std::max_align_t)) {
    p = std::malloc(size);
  } else {
    const std::size_t rounded = (size + align - 1) / align * align;
    p = std::aligned_alloc(align, rounded);
  }
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}
}  // namespace

namespace robogame::test {
std::size_t allocation_count() {
  return g_allocations.load(std::memory_order_relaxed);
}
std::size_t thread_allocation_count() {
  return t_allocations;
}
std::size_t thread_deallocation_count() {
  return t_deallocations;
}
}  // namespace robogame::test

void* operator new(std::size_t size) {
  return counted_alloc(size, alignof(std::max_align_t));
}
void* operator new[](std::size_t size) {
  return counted_alloc(size, alignof(std::max_align_t));
}
void* operator new(std::size_t size, std::align_val_t a) {
  return counted_alloc(size, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return counted_alloc(size, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept {
  if (p != nullptr) {
    ++t_deallocations;
  }
  std::free(p);
}
void operator delete[](void* p) noexcept {
  if (p != nullptr) {
    ++t_deallocations;
  }
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  if (p != nullptr) {
    ++t_deallocations;
  }
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  if (p != nullptr) {
    ++t_deallocations;
  }
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  if (p != nullptr) {
    ++t_deallocations;
  }
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  if (p != nullptr) {
    ++t_deallocations;
  }
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  if (p != nullptr) {
    ++t_deallocations;
  }
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  if (p != nullptr) {
    ++t_deallocations;
  }
  std::free(p);
}
