#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/motion/wheel_odometry.hpp"
#include "test/unit/drive/harness.hpp"

namespace robogame::hal::drive {
namespace {

using motion::WheelOdometry;

TEST(WheelOdometry, StraightAheadOnTheEmulatedDrives) {
  test::DriveRig rig;
  ASSERT_TRUE(rig.ok()) << rig.error;
  ASSERT_TRUE(rig.bring_up());
  const motion::OmniModel model = motion::robotino3();
  WheelOdometry odo(model);
  rig.setpoints = motion::wheels_from_twist(model, core::Twist2{0.2, 0.0, 0.0});
  for (int i = 0; i < 100; ++i) {  // 2 s
    rig.tick();
    odo.update(rig.bus->feedback());
  }
  EXPECT_TRUE(rig.bus->status().ok);
  EXPECT_NEAR(odo.twist().vx, 0.2, 0.002);
  EXPECT_NEAR(odo.twist().vy, 0.0, 0.002);
  // 2 s at 0.2 m/s less the ramp and the motor lag (about 0.1 s), less one tick of feedback delay.
  EXPECT_GT(odo.pose().position.x, 0.35);
  EXPECT_LT(odo.pose().position.x, 0.40);
  EXPECT_NEAR(odo.pose().position.y, 0.0, 0.002);
  EXPECT_NEAR(odo.pose().heading, 0.0, 0.005);
}

TEST(WheelOdometry, TurningOnTheSpot) {
  test::DriveRig rig;
  ASSERT_TRUE(rig.ok()) << rig.error;
  ASSERT_TRUE(rig.bring_up());
  const motion::OmniModel model = motion::robotino3();
  WheelOdometry odo(model);
  rig.setpoints = motion::wheels_from_twist(model, core::Twist2{0.0, 0.0, 0.5});
  for (int i = 0; i < 100; ++i) {
    rig.tick();
    odo.update(rig.bus->feedback());
  }
  EXPECT_NEAR(odo.twist().omega, 0.5, 0.005);
  EXPECT_GT(odo.pose().heading, 0.9);
  EXPECT_LT(odo.pose().heading, 1.0);
  EXPECT_NEAR(odo.pose().position.x, 0.0, 0.002);
  EXPECT_NEAR(odo.pose().position.y, 0.0, 0.002);
}

TEST(WheelOdometry, CountersWrapAndGapsDoNotJump) {
  motion::OmniModel model = motion::robotino3();
  WheelOdometry odo(model);
  WheelFeedback fb;
  fb.valid = true;
  fb.positions_valid = true;
  fb.stamp = core::time_from_ns(1'000'000'000);
  const std::int32_t top = std::numeric_limits<std::int32_t>::max();
  fb.position_counts = {top - 100, 0, -(top - 100)};
  odo.update(fb);
  // +200 counts on motor 1 (across the top) and -200 on motor 3 (across the bottom) in 20 ms: backward
  // motion, vx = (m3 - m1) / (sqrt3 k) < 0.
  fb.stamp += std::chrono::milliseconds(20);
  fb.position_counts[0] = static_cast<std::int32_t>(static_cast<std::uint32_t>(top - 100) + 200U);
  fb.position_counts[2] = static_cast<std::int32_t>(static_cast<std::uint32_t>(-(top - 100)) - 200U);
  odo.update(fb);
  const double x_after_wrap = odo.pose().position.x;
  // 200 counts = 0.1 motor rev = 1/320 wheel rev = 2 pi 0.06 / 320 m along each wheel.
  const double wheel_travel = 2.0 * core::kPi * 0.06 / 320.0;
  EXPECT_NEAR(x_after_wrap, -2.0 * wheel_travel / std::sqrt(3.0), 1e-9);
  // A gap (invalid feedback) then a far position: a fresh start, not a jump.
  fb.valid = false;
  odo.update(fb);
  fb.valid = true;
  fb.stamp += std::chrono::seconds(5);
  fb.position_counts = {123456, 654321, -99999};
  odo.update(fb);
  EXPECT_DOUBLE_EQ(odo.pose().position.x, x_after_wrap);
}

}  // namespace
}  // namespace robogame::hal::drive
