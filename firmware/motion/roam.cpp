#include "firmware/motion/roam.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/core/angles.hpp"
#include "firmware/motion/envelope.hpp"

namespace robogame::motion {

void Roamer::new_leg(core::TimePoint now, double heading) {
  target_heading_ = core::wrap_angle(heading);
  const double lo = std::max(0.1, params_.min_leg_s);
  const double hi = std::max(lo, params_.max_leg_s);
  leg_end_ = now + core::from_seconds(rng_.uniform(lo, hi));
}

void Roamer::restart(const core::Pose2& odometry, core::TimePoint now) {
  new_leg(now, odometry.heading);
  started_ = true;
}

core::Twist2 Roamer::step(const core::Pose2& odometry, std::span<const core::Vec2> obstacles,
                          double swept_radius, core::TimePoint now) {
  if (!started_) {
    restart(odometry, now);
  }
  if (now >= leg_end_) {
    new_leg(now, odometry.heading + rng_.uniform(-core::kPi, core::kPi));
  }
  // Blocked along the target heading: choose the candidate direction (within the laser's view) with the
  // most free distance; ties are broken by a random offset so the walk does not oscillate.
  const double target_local = core::angle_difference(target_heading_, odometry.heading);
  const double ahead_free = free_distance(obstacles, core::unit_vector(target_local), swept_radius);
  if (ahead_free < params_.clearance_m) {
    const std::uint32_t n = std::max<std::uint32_t>(params_.candidates, 2);
    double best_angle = target_local;
    double best_free = -1.0;
    const double jitter = rng_.uniform(-0.05, 0.05);
    for (std::uint32_t i = 0; i < n; ++i) {
      const double a =
          -params_.search_half_angle_rad +
          2.0 * params_.search_half_angle_rad * static_cast<double>(i) / static_cast<double>(n - 1) + jitter;
      const double f = std::min(free_distance(obstacles, core::unit_vector(a), swept_radius), 100.0);
      if (f > best_free) {
        best_free = f;
        best_angle = a;
      }
    }
    if (best_free < params_.clearance_m) {
      // Boxed in within the laser's view (a corner): turn round, always the same way (a target straight
      // behind would flip the turn's sign from tick to tick); what lies behind is seen once turned.
      best_angle = core::kPi - 0.3;
    }
    new_leg(now, odometry.heading + best_angle);
  }
  const double err = core::angle_difference(target_heading_, odometry.heading);
  core::Twist2 t;
  t.omega = std::clamp(params_.turn_gain * err, -params_.max_turn_rate, params_.max_turn_rate);
  if (std::abs(err) < params_.turn_in_place_error) {
    t.vx = params_.speed * std::cos(err);
  }
  return t;
}

}  // namespace robogame::motion
