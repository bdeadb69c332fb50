#pragma once
// Wheel odometry from the drives' feedback: the pose integrated from the encoder positions (exact over any
// number of missed samples) or, without positions, from the velocities, and the measured body velocity.
// Pure: the drives' adapter (hal/drive) hands in samples, nothing is read here.

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/core/pose2.hpp"
#include "firmware/core/time.hpp"
#include "firmware/motion/kinematics.hpp"

namespace robogame::motion {

inline constexpr std::size_t kWheels = 3;

// One sample of the three wheels, as the drives reported it.
struct WheelSample {
  std::array<double, kWheels> motor_rpm{};
  std::array<std::int32_t, kWheels> position_counts{};
  core::TimePoint stamp{};       // when the speeds were measured (the oldest of the three)
  bool valid = false;            // the drives are running (the core judges the stamp's age)
  bool positions_valid = false;  // position_counts came from the encoders of all three
};

class WheelOdometry {
 public:
  // At the origin, no sample yet. Never fails.
  explicit WheelOdometry(const OmniModel& model) : model_(model) {}

  // Takes one sample. A sample with the same stamp as the previous one changes nothing; an invalid one
  // zeroes the measured twist and makes the next valid sample a fresh start (no jump over the gap).
  // Returns nothing; never fails.
  void update(const WheelSample& sample);

  // The integrated pose and the latest measured body velocity (zero after an invalid sample). Never fail.
  const core::Pose2& pose() const { return pose_; }
  const core::Twist2& twist() const { return twist_; }

 private:
  OmniModel model_;
  core::Pose2 pose_;
  core::Twist2 twist_;
  bool have_previous_ = false;
  WheelSample previous_;
};

}  // namespace robogame::motion
