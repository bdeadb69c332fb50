#include "firmware/motion/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace robogame::motion {

namespace {
constexpr double kHalfSqrt3 = std::numbers::sqrt3 / 2.0;
}

double OmniModel::rpm_per_mps() const {
  return 60.0 * gear_ratio / (2.0 * std::numbers::pi * wheel_radius_m);
}

OmniModel robotino3() {
  return OmniModel{};
}

OmniModel robotino2() {
  OmniModel m;
  m.base_radius_m = 0.13;
  m.wheel_radius_m = 0.037;
  m.gear_ratio = 16.0;
  m.encoder_ticks_per_rev = 2048.0;
  return m;
}

WheelSpeeds wheels_from_twist(const OmniModel& model, const core::Twist2& t) {
  const double k = model.rpm_per_mps();
  const double rot = model.base_radius_m * t.omega;
  return {(-kHalfSqrt3 * t.vx + 0.5 * t.vy + rot) * k, (-t.vy + rot) * k,
          (kHalfSqrt3 * t.vx + 0.5 * t.vy + rot) * k};
}

core::Twist2 twist_from_wheels(const OmniModel& model, const WheelSpeeds& m) {
  const double k = model.rpm_per_mps();
  return {(m[2] - m[0]) / (std::numbers::sqrt3 * k), (m[0] + m[2] - 2.0 * m[1]) / (3.0 * k),
          (m[0] + m[1] + m[2]) / (3.0 * k * model.base_radius_m)};
}

double max_motor_rpm(const OmniModel& model, const core::Twist2& twist) {
  const WheelSpeeds w = wheels_from_twist(model, twist);
  return std::max({std::abs(w[0]), std::abs(w[1]), std::abs(w[2])});
}

core::Pose2 integrate(const core::Pose2& pose, const core::Twist2& twist, double dt) {
  if (!(dt > 0.0)) {
    return pose;
  }
  const double mid = pose.heading + 0.5 * twist.omega * dt;
  const core::Vec2 step = core::rotate(twist.linear() * dt, mid);
  return {pose.position + step, core::wrap_angle(pose.heading + twist.omega * dt)};
}

}  // namespace robogame::motion
