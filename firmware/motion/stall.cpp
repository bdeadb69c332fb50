#include "firmware/motion/stall.hpp"

#include <cmath>

#include "firmware/core/angles.hpp"

namespace robogame::motion {

bool StallDetector::update(const StallParams& params, const core::Twist2& commanded,
                           const core::Pose2& odometry, bool drives_fresh, double dt) {
  const double speed = commanded.linear().norm();
  if (!drives_fresh || !known_ || dt <= 0.0 || speed < params.min_commanded_speed) {
    still_ticks_ = 0;
  } else if (core::distance(odometry.position, previous_.position) < params.moved_share * speed * dt) {
    ++still_ticks_;
  } else {
    still_ticks_ = 0;
  }
  previous_ = odometry;
  known_ = true;
  if (still_ticks_ == params.ticks) {
    ++stalls_;
    return true;
  }
  return false;
}

bool StallDetector::felt_points(const core::Twist2& commanded, const core::Pose2& odometry,
                                double half_fov_rad, double rim_m, core::IFixedVector<core::Vec2>& out) {
  const double motion = commanded.linear().angle();
  constexpr int kArcPoints = static_cast<int>(kMaxFeltPoints);
  bool any = false;
  bool fits = true;
  for (int i = 0; i < kArcPoints; ++i) {
    const double bearing = motion - core::kPi / 2 + core::kPi * i / (kArcPoints - 1);
    if (std::abs(core::wrap_angle(bearing)) > half_fov_rad) {
      any = true;
      fits = out.push_back(odometry.transform(core::unit_vector(bearing) * rim_m)) && fits;
    }
  }
  if (!any) {
    fits = out.push_back(odometry.transform(core::unit_vector(motion) * rim_m)) && fits;
  }
  return fits;
}

}  // namespace robogame::motion
