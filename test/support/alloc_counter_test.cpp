#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "test/support/alloc_counter.hpp"

namespace robogame::test {
namespace {

TEST(AllocationCounter, SeesHeapAllocationsAndNotStackWork) {
  AllocationScope scope;
  int stack_values[16] = {};
  for (int i = 0; i < 16; ++i) {
    stack_values[i] = i * i;
  }
  EXPECT_EQ(scope.allocations(), 0U);
  auto heap = std::make_unique<int>(stack_values[3]);
  std::vector<int> v(100);
  EXPECT_EQ(scope.allocations(), 2U);
  EXPECT_EQ(*heap + v[0], 9);
}

}  // namespace
}  // namespace robogame::test
