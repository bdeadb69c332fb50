#include "firmware/controller/controller.hpp"

namespace robogame::controller {

std::uint32_t Controller::stale_reasons(const Inputs& in) const {
  std::uint32_t reasons = kStopNone;
  if (!in.laser.ok || core::age(in.now, in.laser.stamp) > params_.laser_timeout) {
    reasons |= kStopLaserStale;
  }
  if (!in.drives.ok || core::age(in.now, in.drives.stamp) > params_.drives_timeout) {
    reasons |= kStopDrivesStale;
  }
  if (!in.cup.ok || core::age(in.now, in.cup.stamp) > params_.cup_timeout) {
    reasons |= kStopCupStale;
  }
  if (in.loop_overrun) {
    reasons |= kStopLoopOverrun;
  }
  return reasons;
}

void Controller::step(const Inputs& in, Outputs& out) {
  out = Outputs{};
  out.stop_reasons = stale_reasons(in);
  // The game (roam, approach, avoid, evaluate) is not wired in yet: the skeleton always commands zero.
  out.command = core::Twist2{};
}

}  // namespace robogame::controller
