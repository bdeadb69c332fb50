#include "firmware/motion/wheel_odometry.hpp"

namespace robogame::motion {

void WheelOdometry::update(const WheelSample& sample) {
  if (!sample.valid) {
    twist_ = core::Twist2{};
    have_previous_ = false;
    return;
  }
  twist_ = twist_from_wheels(model_, sample.motor_rpm);
  if (!have_previous_) {
    previous_ = sample;
    have_previous_ = true;
    return;
  }
  if (sample.stamp <= previous_.stamp) {
    return;
  }
  const double dt = core::to_seconds(sample.stamp - previous_.stamp);
  WheelSpeeds travel_rpm{};
  if (sample.positions_valid && previous_.positions_valid) {
    // Counter differences in unsigned arithmetic: right across a 32-bit wrap.
    for (std::size_t i = 0; i < kWheels; ++i) {
      const auto delta = static_cast<std::int32_t>(static_cast<std::uint32_t>(sample.position_counts[i]) -
                                                   static_cast<std::uint32_t>(previous_.position_counts[i]));
      travel_rpm[i] = static_cast<double>(delta) / model_.encoder_ticks_per_rev / dt * 60.0;
    }
  } else {
    for (std::size_t i = 0; i < kWheels; ++i) {
      travel_rpm[i] = 0.5 * (sample.motor_rpm[i] + previous_.motor_rpm[i]);
    }
  }
  pose_ = integrate(pose_, twist_from_wheels(model_, travel_rpm), dt);
  previous_ = sample;
}

}  // namespace robogame::motion
