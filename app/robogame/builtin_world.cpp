#include "app/robogame/builtin_world.hpp"

namespace robogame::app {

void BuiltinWorld::read(core::TimePoint now, controller::Inputs& in) {
  if (started_) {
    const double dt = core::to_seconds(now - last_);
    pose_.position += core::rotate(twist_.linear(), pose_.heading) * dt;
    pose_.heading = core::wrap_angle(pose_.heading + twist_.omega * dt);
  }
  started_ = true;
  last_ = now;
  in.new_scan = nullptr;
  in.laser = {true, now};
  in.odometry = pose_;
  in.measured_twist = twist_;
  in.drives = {true, now};
  in.ball_in_cup = true;
  in.cup = {true, now};
}

void BuiltinWorld::write(core::TimePoint /*now*/, const controller::Outputs& out) {
  twist_ = out.command;
}

}  // namespace robogame::app
