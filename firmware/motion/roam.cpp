#include "firmware/motion/roam.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/core/angles.hpp"
#include "firmware/motion/envelope.hpp"

namespace robogame::motion {

namespace {
constexpr double kWayOutStepRad = 0.035;  // about two degrees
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

Roamer::Freest Roamer::way_out(std::span<const core::Vec2> obstacles, double swept_radius) {
  // Only points within escape_free_m + swept_radius can block a direction for escape_free_m; of those,
  // the nearest per two degrees stands for the rest of its bin (within reach they are 2 cm apart at most).
  const double reach = params_.escape_free_m + swept_radius;
  near_d2_.fill(reach * reach);  // an empty bin
  for (const core::Vec2 p : obstacles) {
    const double d2 = p.squared_norm();
    if (!(d2 < reach * reach)) {
      continue;
    }
    const double turns = (std::atan2(p.y, p.x) + core::kPi) / (2.0 * core::kPi);
    const auto bin = std::min(static_cast<std::size_t>(turns * kNearBins), kNearBins - 1);
    if (d2 < near_d2_[bin]) {
      near_d2_[bin] = d2;
      near_[bin] = p;
    }
  }
  std::size_t n_near = 0;
  for (std::size_t b = 0; b < kNearBins; ++b) {
    if (near_d2_[b] < reach * reach) {
      near_[n_near++] = near_[b];  // compacted in place: b >= n_near
    }
  }
  const std::span<const core::Vec2> near(near_.data(), n_near);
  const auto steps = static_cast<std::size_t>(2.0 * params_.search_half_angle_rad / kWayOutStepRad) + 1;
  std::size_t run = 0;
  std::size_t best_run = 0;
  std::size_t best_end = 0;
  for (std::size_t i = 0; i < steps; ++i) {
    const double a = -params_.search_half_angle_rad + kWayOutStepRad * static_cast<double>(i);
    run = free_distance(near, core::unit_vector(a), swept_radius) >= params_.escape_free_m ? run + 1 : 0;
    if (run > best_run) {
      best_run = run;
      best_end = i;
    }
  }
  if (best_run == 0) {
    return {0.0, -1.0};
  }
  const double mid = static_cast<double>(best_end) - 0.5 * static_cast<double>(best_run - 1);
  const double angle = -params_.search_half_angle_rad + kWayOutStepRad * mid;
  return {angle, std::min(free_distance(obstacles, core::unit_vector(angle), swept_radius), 100.0)};
}

core::Twist2 Roamer::step(const core::Pose2& odometry, std::span<const core::Vec2> obstacles,
                          double swept_radius, core::TimePoint now) {
  if (!started_) {
    restart(odometry, now);
  }
  if (now >= leg_end_) {
    new_leg(now, odometry.heading + rng_.uniform(-core::kPi, core::kPi));
  }
  const double target_local = core::angle_difference(target_heading_, odometry.heading);
  // A turn round is finished before the next choice: choosing again on every tick of it would set the
  // target half a turn ahead each time and spin the robot on the spot for ever.
  turning_round_ = turning_round_ && std::abs(target_local) > params_.turn_in_place_error;
  // Blocked along the target heading: choose the candidate direction (within the laser's view) with the
  // most free distance; ties are broken by a random offset so the walk does not oscillate.
  if (!turning_round_ &&
      free_distance(obstacles, core::unit_vector(target_local), swept_radius) < params_.clearance_m) {
    const double jitter = rng_.uniform(-0.05, 0.05);
    Freest best =
        freest_direction(obstacles, swept_radius, std::max<std::uint32_t>(params_.candidates, 2), jitter);
    if (best.free < params_.escape_free_m) {
      // Looks boxed in, but the way out may be a few degrees wide (a table leg beside the robot in a
      // corner), narrower than the candidates' spacing.
      const Freest exit = way_out(obstacles, swept_radius);
      if (exit.free > best.free) {
        best = exit;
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
