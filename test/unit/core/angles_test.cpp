#include <gtest/gtest.h>

#include <limits>

#include "firmware/core/angles.hpp"

namespace robogame::core {
namespace {

TEST(WrapAngle, StaysInHalfOpenRange) {
  for (double a = -50.0; a <= 50.0; a += 0.01) {
    const double w = wrap_angle(a);
    ASSERT_GE(w, -kPi);
    ASSERT_LT(w, kPi);
    ASSERT_NEAR(std::cos(w), std::cos(a), 1e-9);
    ASSERT_NEAR(std::sin(w), std::sin(a), 1e-9);
  }
}

TEST(WrapAngle, KnownValues) {
  EXPECT_NEAR(wrap_angle(kPi), -kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(-3 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(wrap_angle(0.25), 0.25);
}

TEST(WrapAngle, NonFiniteIsPassedThrough) {
  EXPECT_TRUE(std::isnan(wrap_angle(std::numeric_limits<double>::quiet_NaN())));
}

TEST(AngleDifference, TakesShortWayAcrossPi) {
  EXPECT_NEAR(angle_difference(deg_to_rad(170), deg_to_rad(-170)), deg_to_rad(-20), 1e-12);
  EXPECT_NEAR(angle_difference(deg_to_rad(-170), deg_to_rad(170)), deg_to_rad(20), 1e-12);
}

}  // namespace
}  // namespace robogame::core
