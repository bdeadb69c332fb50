// The base stalling against something unseen: found once per stall, not on a moving base, a slow command
// or stale drives; felt on the leading half of the rim beyond the laser's view.

#include <gtest/gtest.h>

#include <cmath>

#include "firmware/core/angles.hpp"
#include "firmware/motion/stall.hpp"

namespace robogame::motion {
namespace {

constexpr double kTick = 0.02;

// Ticks of a base told `command` that moves `share` of it; returns the ticks on which a stall was found.
int stalls_over(StallDetector& d, const core::Twist2& command, double share, int ticks, bool fresh = true) {
  core::Pose2 odometry{1.0, 2.0, 0.5};
  int found = 0;
  for (int i = 0; i < ticks; ++i) {
    found += d.update(StallParams{}, command, odometry, fresh, kTick) ? 1 : 0;
    odometry.position += core::rotate(command.linear(), odometry.heading) * (share * kTick);
  }
  return found;
}

TEST(Stall, ACommandedBaseThatDoesNotMoveIsFoundOnce) {
  StallDetector d;
  EXPECT_EQ(stalls_over(d, {0.0, 0.3, 0.0}, 0.0, 50), 1);
  EXPECT_EQ(d.stalls(), 1U);
}

TEST(Stall, AMovingBaseASlowCommandOrStaleDrivesAreNoStall) {
  StallDetector moving;
  EXPECT_EQ(stalls_over(moving, {0.3, 0.0, 0.0}, 0.9, 100), 0);
  StallDetector slow;
  EXPECT_EQ(stalls_over(slow, {0.05, 0.0, 0.0}, 0.0, 100), 0);
  StallDetector stale;
  EXPECT_EQ(stalls_over(stale, {0.3, 0.0, 0.0}, 0.0, 100, false), 0);
}

TEST(Stall, MovingOnAfterAStallAndStallingAgainIsASecondStall) {
  StallDetector d;
  EXPECT_EQ(stalls_over(d, {0.3, 0.0, 0.0}, 0.0, 10), 1);
  EXPECT_EQ(stalls_over(d, {0.3, 0.0, 0.0}, 1.0, 10), 0);
  EXPECT_EQ(stalls_over(d, {0.3, 0.0, 0.0}, 0.0, 10), 1);
}

TEST(Stall, FeltOnTheLeadingFlankBeyondTheView) {
  // Moving to the left (bearing pi/2) with a view of 2 rad to each side: the leading half spans 0 to pi,
  // of which 2 to pi is blind. Every point lies on the rim there.
  const core::Pose2 odometry{1.0, 2.0, 0.3};
  core::FixedVector<core::Vec2, StallDetector::kMaxFeltPoints> felt;
  ASSERT_TRUE(StallDetector::felt_points({0.0, 0.3, 0.0}, odometry, 2.0, 0.24, felt));
  ASSERT_GT(felt.size(), 2U);
  for (const core::Vec2 p : felt) {
    const core::Vec2 robot = odometry.inverse_transform(p);
    EXPECT_NEAR(robot.norm(), 0.24, 1e-9);
    EXPECT_GT(std::abs(robot.angle()), 2.0);
    EXPECT_GT(robot.y, -1e-9);  // the leading (left) half
  }
  // Straight ahead all of the leading half is in view: felt ahead.
  felt.clear();
  ASSERT_TRUE(StallDetector::felt_points({0.3, 0.0, 0.0}, odometry, 2.0, 0.24, felt));
  ASSERT_EQ(felt.size(), 1U);
  const core::Vec2 ahead = odometry.inverse_transform(felt[0]);
  EXPECT_NEAR(ahead.x, 0.24, 1e-9);
  EXPECT_NEAR(ahead.y, 0.0, 1e-9);
}

}  // namespace
}  // namespace robogame::motion
