#include <gtest/gtest.h>

#include <string>

#include "firmware/core/fixed_vector.hpp"

namespace robogame::core {
namespace {

// Sums through the size-free interface: code that takes IFixedVector<T>& is not templated on N.
int sum(const IFixedVector<int>& v) {
  int s = 0;
  for (int x : v) {
    s += x;
  }
  return s;
}

TEST(FixedVector, FullVectorRefusesAndStaysValid) {
  FixedVector<int, 3> v;
  EXPECT_TRUE(v.push_back(1));
  EXPECT_TRUE(v.push_back(2));
  EXPECT_TRUE(v.push_back(3));
  EXPECT_TRUE(v.full());
  EXPECT_FALSE(v.push_back(4));
  EXPECT_EQ(v.size(), 3U);
  EXPECT_EQ(sum(v), 6);
}

TEST(FixedVector, SwapRemoveAndPop) {
  FixedVector<int, 4> v;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(v.push_back(i));
  }
  v.swap_remove(1);  // last element (3) moves into slot 1
  ASSERT_EQ(v.size(), 3U);
  EXPECT_EQ(v[1], 3);
  v.pop_back();
  EXPECT_EQ(v.size(), 2U);
  v.swap_remove(7);  // out of range: no effect
  EXPECT_EQ(v.size(), 2U);
}

TEST(FixedVector, CopyOwnsItsStorage) {
  FixedVector<std::string, 2> a;
  ASSERT_TRUE(a.emplace_back("left"));
  FixedVector<std::string, 2> b = a;
  b[0] = "right";
  EXPECT_EQ(a[0], "left");
  EXPECT_EQ(b[0], "right");
  a = b;
  EXPECT_EQ(a[0], "right");
  EXPECT_NE(a.data(), b.data());
}

TEST(FixedVector, AssignTruncatesAtCapacity) {
  const int src[] = {1, 2, 3, 4, 5};
  FixedVector<int, 3> v;
  EXPECT_FALSE(v.assign(std::begin(src), std::end(src)));
  EXPECT_EQ(v.size(), 3U);
  EXPECT_EQ(v.back(), 3);
}

}  // namespace
}  // namespace robogame::core
