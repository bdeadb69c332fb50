#pragma once
// Omni-drive kinematics of the Robotino bases (three wheels at 120 degrees), facts.md section 5: body
// velocity (x forward, y left, omega counter-clockwise) to motor speeds in rpm and back, and odometry.

#include <array>

#include "firmware/core/pose2.hpp"

namespace robogame::motion {

struct OmniModel {
  double base_radius_m = 0.175;  // centre to wheel contact
  double wheel_radius_m = 0.060;
  double gear_ratio = 32.0;               // motor revolutions per wheel revolution
  double encoder_ticks_per_rev = 2000.0;  // per motor revolution (for the drives adapter)
  double max_motor_rpm = 3000.0;          // ours (as app/config): the drives' rated speed; check on hardware

  // rpm of a motor per m/s at the wheel rim: 60 * gear / (2 pi rw).
  double rpm_per_mps() const;
};

// Robotino 3: rb 0.175 m, rw 0.060 m, 32:1. Returns the model; never fails.
OmniModel robotino3();
// Robotino 1/2: rb 0.13 m, rw 0.037 m, 16:1, 2048 ticks. Returns the model; never fails.
OmniModel robotino2();

// Motor speeds in rpm, motors 1..3 in the OpenRobotino order.
using WheelSpeeds = std::array<double, 3>;

// Motor speeds for a body velocity. Returns them; never fails (non-finite in, non-finite out).
WheelSpeeds wheels_from_twist(const OmniModel& model, const core::Twist2& twist);
// Body velocity from measured motor speeds (the inverse). Returns it; never fails.
core::Twist2 twist_from_wheels(const OmniModel& model, const WheelSpeeds& rpm);

// Largest |rpm| over the three motors for a twist. Returns it.
double max_motor_rpm(const OmniModel& model, const core::Twist2& twist);

// Odometry: the pose after moving with a constant body twist for dt seconds (heading at mid-step).
// Returns the new pose; dt <= 0 returns the pose unchanged.
core::Pose2 integrate(const core::Pose2& pose, const core::Twist2& twist, double dt);

}  // namespace robogame::motion
