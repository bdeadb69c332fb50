#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "firmware/motion/kinematics.hpp"
#include "firmware/motion/limits.hpp"

namespace robogame::motion {
namespace {

TEST(Kinematics, ForwardMotionDrivesTheFrontWheelsOppositeAndTheRearWheelNot) {
  const OmniModel m = robotino3();
  const WheelSpeeds w = wheels_from_twist(m, {1.0, 0.0, 0.0});
  const double k = 60.0 * 32.0 / (2.0 * std::numbers::pi * 0.060);
  EXPECT_NEAR(m.rpm_per_mps(), k, 1e-9);
  EXPECT_NEAR(w[0], -std::sqrt(3.0) / 2.0 * k, 1e-9);
  EXPECT_NEAR(w[1], 0.0, 1e-9);
  EXPECT_NEAR(w[2], std::sqrt(3.0) / 2.0 * k, 1e-9);
}

TEST(Kinematics, SidewaysAndRotation) {
  const OmniModel m = robotino2();
  const double k = 60.0 * 16.0 / (2.0 * std::numbers::pi * 0.037);
  const WheelSpeeds side = wheels_from_twist(m, {0.0, 0.5, 0.0});
  EXPECT_NEAR(side[0], 0.25 * k, 1e-9);
  EXPECT_NEAR(side[1], -0.5 * k, 1e-9);
  EXPECT_NEAR(side[2], 0.25 * k, 1e-9);
  const WheelSpeeds spin = wheels_from_twist(m, {0.0, 0.0, 2.0});
  for (const double s : spin) {
    EXPECT_NEAR(s, 0.13 * 2.0 * k, 1e-9);
  }
}

TEST(Kinematics, WheelsToTwistInvertsTwistToWheelsForBothModels) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const OmniModel& m : {robotino3(), robotino2()}) {
    for (int i = 0; i < 1000; ++i) {
      const core::Twist2 t{u(rng), u(rng), 3.0 * u(rng)};
      const core::Twist2 back = twist_from_wheels(m, wheels_from_twist(m, t));
      ASSERT_NEAR(back.vx, t.vx, 1e-12);
      ASSERT_NEAR(back.vy, t.vy, 1e-12);
      ASSERT_NEAR(back.omega, t.omega, 1e-12);
    }
  }
}

TEST(Kinematics, OdometryIntegratesAStraightLineAndACircle) {
  core::Pose2 p{1.0, 2.0, core::kPi / 2};
  p = integrate(p, {0.5, 0.0, 0.0}, 2.0);
  EXPECT_NEAR(p.position.x, 1.0, 1e-12);
  EXPECT_NEAR(p.position.y, 3.0, 1e-12);
  // A full circle of radius 1 in 400 steps comes back near the start.
  core::Pose2 c{};
  for (int i = 0; i < 400; ++i) {
    c = integrate(c, {1.0, 0.0, 1.0}, 2.0 * core::kPi / 400.0);
  }
  EXPECT_NEAR(c.position.x, 0.0, 1e-3);
  EXPECT_NEAR(c.position.y, 0.0, 1e-3);
  EXPECT_EQ(integrate(c, {1.0, 1.0, 1.0}, -1.0).position, c.position);
}

TEST(Limits, ClampSpeedKeepsDirection) {
  const MotionLimits l;
  const core::Twist2 t = clamp_speed(l, {3.0, 4.0, -9.0});
  EXPECT_NEAR(std::hypot(t.vx, t.vy), l.max_linear_speed, 1e-12);
  EXPECT_NEAR(t.vy / t.vx, 4.0 / 3.0, 1e-12);
  EXPECT_EQ(t.omega, -l.max_angular_speed);
  EXPECT_EQ(clamp_speed(l, {NAN, 0.0, 0.0}), core::Twist2{});
}

TEST(Limits, WheelClampScalesUniformlyToTheMotorLimit) {
  OmniModel m = robotino3();
  m.max_motor_rpm = 1000.0;
  const core::Twist2 t = clamp_wheels(m, {0.5, 0.2, 1.0});
  EXPECT_NEAR(max_motor_rpm(m, t), 1000.0, 1e-6);
  EXPECT_NEAR(t.vy / t.vx, 0.4, 1e-12);
  EXPECT_NEAR(t.omega / t.vx, 2.0, 1e-12);
}

TEST(Limits, AccelerationIsLimitedPerTick) {
  const MotionLimits l;
  const core::Twist2 t = limit_acceleration(l, {}, {0.6, 0.0, 1.5}, 0.02);
  EXPECT_NEAR(t.vx, l.max_linear_accel * 0.02, 1e-12);
  EXPECT_NEAR(t.omega, l.max_angular_accel * 0.02, 1e-12);
  EXPECT_EQ(limit_acceleration(l, {0.1, 0.0, 0.0}, {0.6, 0.0, 0.0}, 0.0).vx, 0.1);
}

}  // namespace
}  // namespace robogame::motion
