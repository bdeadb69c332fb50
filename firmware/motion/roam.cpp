#include "firmware/motion/roam.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/core/angles.hpp"
#include "firmware/motion/envelope.hpp"

namespace robogame::motion {

namespace {
constexpr double kFineStepRad = 0.0175;  // about one degree
}  // namespace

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

Roamer::Freest Roamer::freest_direction(std::span<const core::Vec2> obstacles, double swept_radius,
                                        std::uint32_t n, double offset) const {
  Freest best{0.0, -1.0};
  for (std::uint32_t i = 0; i < n; ++i) {
    const double a =
        -params_.search_half_angle_rad +
        2.0 * params_.search_half_angle_rad * static_cast<double>(i) / static_cast<double>(n - 1) + offset;
    const double f = std::min(free_distance(obstacles, core::unit_vector(a), swept_radius), 100.0);
    if (f > best.free) {
      best = {a, f};
    }
  }
  return best;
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
  // A turn round is finished before the next choice: choosing again on every tick of it would set the
  // target half a turn ahead each time and spin the robot on the spot for ever.
  turning_round_ = turning_round_ && std::abs(target_local) > params_.turn_in_place_error;
  const double ahead_free =
      turning_round_ ? 0.0 : free_distance(obstacles, core::unit_vector(target_local), swept_radius);
  if (!turning_round_ && ahead_free < params_.clearance_m) {
    const double jitter = rng_.uniform(-0.05, 0.05);
    Freest best =
        freest_direction(obstacles, swept_radius, std::max<std::uint32_t>(params_.candidates, 2), jitter);
    if (best.free < params_.clearance_m) {
      // A tight spot: the way out may be a few degrees wide (a table leg beside the robot in a corner),
      // narrower than the candidates' spacing. Look again at one-degree steps.
      const auto fine = static_cast<std::uint32_t>(2.0 * params_.search_half_angle_rad / kFineStepRad) + 1;
      const Freest closer = freest_direction(obstacles, swept_radius, std::max(fine, 2U), 0.0);
      if (closer.free > best.free) {
        best = closer;
      }
    }
    if (best.free < params_.escape_free_m) {
      // Boxed in within the laser's view (a corner): turn round, always the same way (a target straight
      // behind would flip the turn's sign from tick to tick); what lies behind is seen once turned.
      best.angle = core::kPi - 0.3;
      turning_round_ = true;
    }
    // Otherwise the freest direction, even when it is short of clearance_m: the way out of a tight spot.
    new_leg(now, odometry.heading + best.angle);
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
