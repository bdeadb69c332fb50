#pragma once
// A minimal world for running the service without a robot: it integrates the commanded body velocity into
// an odometry pose and reports every device as present and fresh. It has no laser scans and no person, so
// the game never starts; it exists to exercise the loop, the timing and the shutdown path end to end.
// The simulated world with people lives in robogame-sim.

#include "app/robogame/devices.hpp"

namespace robogame::app {

class BuiltinWorld final : public Devices {
 public:
  void read(core::TimePoint now, controller::Inputs& in) override;
  void write(core::TimePoint now, const controller::Outputs& out) override;

  const core::Pose2& pose() const { return pose_; }

 private:
  core::Pose2 pose_;
  core::Twist2 twist_;
  core::TimePoint last_{};
  bool started_ = false;
};

}  // namespace robogame::app
