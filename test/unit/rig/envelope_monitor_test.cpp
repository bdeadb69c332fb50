#include <gtest/gtest.h>

#include "app/robogame-rig/rig/envelope_monitor.hpp"

namespace robogame::rig {
namespace {

EnvelopeSample sample(double t, double vx, double heading = 0.0, core::Vec2 person = {10.0, 10.0}) {
  EnvelopeSample s;
  s.t_s = t;
  s.body_twist = {vx, 0.0, 0.0};
  s.robot = core::Pose2{0.0, 0.0, heading};
  s.person = person;
  return s;
}

TEST(EnvelopeMonitor, SpeedAboveTheLimitAndToleranceIsCounted) {
  EnvelopeMonitor m(EnvelopeParams{});
  EXPECT_EQ(m.check(sample(0.00, 0.62)), 0U);  // within 5 %
  EXPECT_EQ(m.check(sample(1.00, 0.62)), 0U);
  EXPECT_EQ(m.check(sample(2.00, 0.64)), 1U);
  EXPECT_EQ(m.counters().speed_violations, 1U);
  EXPECT_DOUBLE_EQ(m.counters().first_speed.t_s, 2.0);
  EXPECT_NEAR(m.counters().max_speed, 0.64, 1e-12);
}

TEST(EnvelopeMonitor, SpeedingUpTooFastIsCountedButHardBrakingIsNot) {
  EnvelopeMonitor m(EnvelopeParams{});
  EXPECT_EQ(m.check(sample(0.00, 0.0)), 0U);
  EXPECT_EQ(m.check(sample(0.02, 0.02)), 0U);  // 1.0 m/s^2
  EXPECT_EQ(m.check(sample(0.04, 0.08)), 2U);  // 3.0 m/s^2 > 1.5
  EXPECT_EQ(m.check(sample(0.06, 0.0)), 0U);   // -4 m/s^2: a quick stop
  EXPECT_EQ(m.counters().accel_violations, 1U);
  EXPECT_NEAR(m.counters().max_brake, 4.0, 1e-9);
  // The same speed in another direction (heading turned) is not speeding up.
  EXPECT_EQ(m.check(sample(0.08, 0.3, 0.0)), 2U);
  EXPECT_EQ(m.check(sample(1.08, 0.3, 1.0)), 0U);
}

TEST(EnvelopeMonitor, OnlyTheRobotMovingTowardsANearPersonIsAViolation) {
  EnvelopeMonitor m(EnvelopeParams{});
  // Person 0.3 m ahead: standing still or backing away is fine, moving towards is not.
  EXPECT_EQ(m.check(sample(0.0, 0.0, 0.0, {0.3, 0.0})), 0U);
  EXPECT_EQ(m.check(sample(1.0, -0.2, 0.0, {0.3, 0.0})), 0U);
  EXPECT_EQ(m.check(sample(2.0, 0.04, 0.0, {0.3, 0.0})), 0U);  // below approach_speed
  EXPECT_EQ(m.check(sample(3.0, 0.2, 0.0, {0.3, 0.0})), 4U);
  // Moving towards a person at 0.42 m: inside 0.45 but within the 0.05 tolerance.
  EXPECT_EQ(m.check(sample(4.0, 0.2, 0.0, {0.42, 0.0})), 0U);
  // Sideways past a near person is not towards them.
  EXPECT_EQ(m.check(sample(5.0, 0.2, 0.0, {0.0, 0.3})), 0U);
  EXPECT_EQ(m.counters().person_violations, 1U);
  EXPECT_NEAR(m.counters().first_person.value, 0.3, 1e-12);
  EXPECT_NEAR(m.counters().min_moving_distance, 0.3, 1e-12);
}

}  // namespace
}  // namespace robogame::rig
