#pragma once
// Counts calls of the global operator new in this process, so a test can assert that a piece of code does
// not allocate. Link robogame_alloc_counter into the test binary; it replaces the global operators.

#include <cstddef>

namespace robogame::test {

// Number of global operator new calls since the process started (all threads).
std::size_t allocation_count();

// Calls of the global operator new and operator delete made by the calling thread since it started: for
// code that must not allocate or free while other threads (helpers, emulators) do.
std::size_t thread_allocation_count();
std::size_t thread_deallocation_count();

// Counts the allocations made between construction and allocations().
class AllocationScope {
 public:
  AllocationScope() : start_(allocation_count()) {}
  std::size_t allocations() const { return allocation_count() - start_; }

 private:
  std::size_t start_;
};

}  // namespace robogame::test
