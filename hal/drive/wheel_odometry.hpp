#pragma once
// Wheel odometry from the drives' feedback: the pose integrated from the encoder
// positions (TPDO2; exact over any number of missed samples) or, without positions, from the velocities, and
// the measured body velocity from velocity actual. Kinematics are firmware/motion's.

#include "firmware/motion/kinematics.hpp"
#include "hal/drive/drive_bus.hpp"

namespace robogame::hal::drive {

class WheelOdometry {
 public:
  // At the origin, no sample yet. Never fails.
  explicit WheelOdometry(const motion::OmniModel& model) : model_(model) {}

  // Takes one feedback sample. A sample with the same stamp as the previous one changes nothing; an invalid
  // one zeroes the measured twist and makes the next valid sample a fresh start (no jump over the gap).
  // Returns nothing; never fails.
  void update(const WheelFeedback& feedback);

  // The integrated pose and the latest measured body velocity (zero after an invalid sample). Never fail.
  const core::Pose2& pose() const { return pose_; }
  const core::Twist2& twist() const { return twist_; }

 private:
  motion::OmniModel model_;
  core::Pose2 pose_;
  core::Twist2 twist_;
  bool have_previous_ = false;
  WheelFeedback previous_;
};

}  // namespace robogame::hal::drive
