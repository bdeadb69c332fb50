#include "firmware/motion/blind_memory.hpp"

#include <cmath>

namespace robogame::motion {

bool BlindMemory::keep(const BlindMemoryParams& params, double half_fov_rad, const core::Pose2& odometry,
                       core::TimePoint now, const Remembered& r) const {
  if (core::to_seconds(now - r.seen) > params.max_age_s) {
    return false;
  }
  const core::Vec2 p = odometry.inverse_transform(r.world);
  if (p.squared_norm() > params.radius_m * params.radius_m) {
    return false;
  }
  // In view again: the new scan says whether it is still there. The margin keeps the points near the edge
  // of the view, which the laser (ahead of the centre) may not see.
  return std::abs(p.angle()) > half_fov_rad - params.fov_margin_rad;
}

void BlindMemory::on_new_scan(const BlindMemoryParams& params, double half_fov_rad,
                              std::span<const core::Vec2> previous, const core::Pose2& previous_odometry,
                              const core::Pose2& odometry, core::TimePoint now) {
  if (!params.enabled) {
    points_.clear();
    return;
  }
  std::size_t kept = 0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (keep(params, half_fov_rad, odometry, now, points_[i])) {
      points_[kept++] = points_[i];
    }
  }
  while (points_.size() > kept) {
    points_.pop_back();
  }
  const std::size_t step = params.decimation == 0 ? 1 : params.decimation;
  for (std::size_t i = 0; i < previous.size(); i += step) {
    const Remembered r{previous_odometry.transform(previous[i]), now};
    if (!keep(params, half_fov_rad, odometry, now, r)) {
      continue;
    }
    if (!points_.push_back(r)) {
      ++dropped_;
    }
  }
}

bool BlindMemory::add_felt(core::Vec2 world, core::TimePoint now) {
  if (!points_.push_back({world, now})) {
    ++dropped_;
    return false;
  }
  return true;
}

bool BlindMemory::append_in_robot_frame(const core::Pose2& odometry,
                                        core::IFixedVector<core::Vec2>& out) const {
  // One rotation for all points (Pose2::inverse_transform would take a sine and cosine per point, every
  // tick).
  const double c = std::cos(odometry.heading);
  const double s = std::sin(odometry.heading);
  for (const Remembered& r : points_) {
    const core::Vec2 d = r.world - odometry.position;
    if (!out.push_back({c * d.x + s * d.y, -s * d.x + c * d.y})) {
      return false;
    }
  }
  return true;
}

}  // namespace robogame::motion
