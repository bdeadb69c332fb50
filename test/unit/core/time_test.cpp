#include <gtest/gtest.h>

#include "firmware/core/time.hpp"

namespace robogame::core {
namespace {

TEST(Time, ConversionsRoundTrip) {
  EXPECT_EQ(to_ns(time_from_ns(123456789)), 123456789);
  EXPECT_EQ(from_seconds(0.02).count(), 20'000'000);
  EXPECT_DOUBLE_EQ(to_seconds(Duration(1'500'000'000)), 1.5);
}

TEST(Time, AgeOfFutureSampleIsZero) {
  const TimePoint now = time_from_ns(1'000);
  EXPECT_EQ(age(now, time_from_ns(400)).count(), 600);
  EXPECT_EQ(age(now, time_from_ns(5'000)).count(), 0);
}

}  // namespace
}  // namespace robogame::core
