#pragma once
// Roaming: a random walk that avoids what the laser sees. The robot drives forward (where the laser
// looks) along a target heading that changes at random intervals, and turns towards the freest direction
// when something is ahead. The generator is held in the state and seeded, so a run can be replayed.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/core/pose2.hpp"
#include "firmware/core/random.hpp"
#include "firmware/core/time.hpp"

namespace robogame::motion {

struct RoamParams {
  double speed = 0.25;               // m/s forward while roaming
  double turn_gain = 1.5;            // rad/s per rad of heading error
  double max_turn_rate = 1.0;        // rad/s
  double turn_in_place_error = 0.6;  // rad: larger heading errors turn on the spot
  double clearance_m = 0.8;          // free distance ahead below which a new direction is chosen
  double min_leg_s = 3.0;            // a random heading is kept for a time in [min_leg, max_leg]
  double max_leg_s = 10.0;
  double search_half_angle_rad = 1.9;  // candidate directions lie within this angle of ahead (laser view)
  std::uint32_t candidates = 15;       // directions examined when something is ahead
  // When no direction is clear for clearance_m, the freest is still taken if it is free for this far
  // (a robot wedged between a table leg and a corner creeps out); otherwise the robot turns round.
  double escape_free_m = 0.3;
  std::uint64_t seed = 1;
};

class Roamer {
 public:
  explicit Roamer(const RoamParams& params) : params_(params), rng_(params.seed) {}

  // Starts roaming from the current pose: a new leg begins now. Never fails.
  void restart(const core::Pose2& odometry, core::TimePoint now);

  // Desired body velocity for this tick from the odometry pose and the obstacle points (robot frame).
  // swept_radius is the robot's radius plus margin. Returns the twist; never fails.
  core::Twist2 step(const core::Pose2& odometry, std::span<const core::Vec2> obstacles, double swept_radius,
                    core::TimePoint now);

  double target_heading() const { return target_heading_; }
  std::uint64_t rng_state() const { return rng_.state(); }

 private:
  struct Freest {
    double angle;  // robot frame
    double free;   // m, capped at 100
  };
  void new_leg(core::TimePoint now, double heading);
  // The direction of n evenly spaced over the search angle (shifted by offset) with the most free distance.
  Freest freest_direction(std::span<const core::Vec2> obstacles, double swept_radius, std::uint32_t n,
                          double offset) const;
  // The way out of a pocket: the middle of the widest run of two-degree steps free for escape_free_m.
  // free < 0 when there is none.
  Freest way_out(std::span<const core::Vec2> obstacles, double swept_radius);

  static constexpr std::size_t kNearBins = 180;  // one per two degrees around the robot

  RoamParams params_;
  core::SplitMix64 rng_;
  double target_heading_ = 0.0;
  core::TimePoint leg_end_{};
  bool started_ = false;
  bool turning_round_ = false;  // boxed in: turning round before choosing again
  // way_out's working set: the nearest point per two degrees within reach, so its work is bounded however
  // many points the scan and the blind memory hold.
  std::array<core::Vec2, kNearBins> near_{};
  std::array<double, kNearBins> near_d2_{};
};

}  // namespace robogame::motion
