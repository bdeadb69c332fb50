#include <gtest/gtest.h>

#include <limits>

#include "firmware/core/time.hpp"

namespace robogame::core {
namespace {

TEST(Time, ConversionsRoundTrip) {
  EXPECT_EQ(to_ns(time_from_ns(123456789)), 123456789);
  EXPECT_EQ(from_seconds(0.02).count(), 20'000'000);
  EXPECT_DOUBLE_EQ(to_seconds(Duration(1'500'000'000)), 1.5);
}

TEST(Time, FromSecondsSaturatesInsteadOfOverflowing) {
  EXPECT_EQ(from_seconds(std::numeric_limits<double>::infinity()), Duration::max());
  EXPECT_EQ(from_seconds(1e10), Duration::max());
  EXPECT_EQ(from_seconds(1e300), Duration::max());
  EXPECT_EQ(from_seconds(-1e300), Duration::min());
  EXPECT_EQ(from_seconds(-std::numeric_limits<double>::infinity()), Duration::min());
  EXPECT_EQ(from_seconds(std::numeric_limits<double>::quiet_NaN()), Duration::zero());
  EXPECT_EQ(from_seconds(9.2e9).count(), 9'200'000'000'000'000'000);  // just inside the range
  EXPECT_EQ(from_seconds(-1.5).count(), -1'500'000'000);
}

TEST(Time, AgeOfFutureSampleIsZero) {
  const TimePoint now = time_from_ns(1'000);
  EXPECT_EQ(age(now, time_from_ns(400)).count(), 600);
  EXPECT_EQ(age(now, time_from_ns(5'000)).count(), 0);
}

}  // namespace
}  // namespace robogame::core
