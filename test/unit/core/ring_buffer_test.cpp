#include <gtest/gtest.h>

#include "firmware/core/ring_buffer.hpp"

namespace robogame::core {
namespace {

TEST(RingBuffer, FifoOrderAcrossWrap) {
  RingBuffer<int, 3> rb;
  for (int round = 0; round < 5; ++round) {
    ASSERT_TRUE(rb.push(round * 10));
    ASSERT_TRUE(rb.push(round * 10 + 1));
    EXPECT_EQ(rb.pop().value(), round * 10);
    EXPECT_EQ(rb.pop().value(), round * 10 + 1);
  }
  EXPECT_FALSE(rb.pop().has_value());
}

TEST(RingBuffer, PushRefusesWhenFull) {
  RingBuffer<int, 2> rb;
  ASSERT_TRUE(rb.push(1));
  ASSERT_TRUE(rb.push(2));
  EXPECT_FALSE(rb.push(3));
  EXPECT_EQ(rb.oldest(), 1);
  EXPECT_EQ(rb.newest(), 2);
}

TEST(RingBuffer, PushOverwriteDropsOldest) {
  RingBuffer<int, 2> rb;
  EXPECT_FALSE(rb.push_overwrite(1));
  EXPECT_FALSE(rb.push_overwrite(2));
  EXPECT_TRUE(rb.push_overwrite(3));
  EXPECT_EQ(rb.size(), 2U);
  EXPECT_EQ(rb[0], 2);
  EXPECT_EQ(rb[1], 3);
}

}  // namespace
}  // namespace robogame::core
