#include "hal/drive/wheel_odometry.hpp"

namespace robogame::hal::drive {

void WheelOdometry::update(const WheelFeedback& feedback) {
  if (!feedback.valid) {
    twist_ = core::Twist2{};
    have_previous_ = false;
    return;
  }
  twist_ = motion::twist_from_wheels(model_, feedback.motor_rpm);
  if (!have_previous_) {
    previous_ = feedback;
    have_previous_ = true;
    return;
  }
  if (feedback.stamp <= previous_.stamp) {
    return;
  }
  const double dt = core::to_seconds(feedback.stamp - previous_.stamp);
  motion::WheelSpeeds travel_rpm{};
  if (feedback.positions_valid && previous_.positions_valid) {
    // Counter differences in unsigned arithmetic: right across a 32-bit wrap.
    for (std::size_t i = 0; i < kDrives; ++i) {
      const auto delta = static_cast<std::int32_t>(static_cast<std::uint32_t>(feedback.position_counts[i]) -
                                                   static_cast<std::uint32_t>(previous_.position_counts[i]));
      travel_rpm[i] = static_cast<double>(delta) / model_.encoder_ticks_per_rev / dt * 60.0;
    }
  } else {
    for (std::size_t i = 0; i < kDrives; ++i) {
      travel_rpm[i] = 0.5 * (feedback.motor_rpm[i] + previous_.motor_rpm[i]);
    }
  }
  pose_ = motion::integrate(pose_, motion::twist_from_wheels(model_, travel_rpm), dt);
  previous_ = feedback;
}

}  // namespace robogame::hal::drive
