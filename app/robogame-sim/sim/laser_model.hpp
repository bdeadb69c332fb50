#pragma once
// The simulated Hokuyo URG-04LX (facts.md section 3): 682 steps of 0.3515625 degrees from -2.08621 rad to
// +2.09235 rad, 20 mm to 5.6 m, a scan every 100 ms, mounted 0.35 m above the floor on the robot. Ranges
// get Gaussian noise (10 mm up to 1 m, 1 % beyond, as the data sheet states) and random dropouts; beyond the
// maximum range a beam reads 0 (no return), as the real driver reports it.

#include <array>
#include <cstdint>
#include <span>

#include "app/robogame-sim/sim/geometry.hpp"
#include "app/robogame-sim/sim/random.hpp"
#include "firmware/core/laser_scan.hpp"
#include "firmware/core/pose2.hpp"

namespace robogame::sim {

struct LaserParams {
  std::uint16_t steps = 682;             // AMIN 44 .. AMAX 725
  double angle_min = -2.0862138;         // rad, (44 - 384) * 2 pi / 1024
  double angle_increment = 0.006135923;  // rad, 2 pi / 1024
  double range_min = 0.02;               // m
  double range_max = 5.6;                // m
  double period_s = 0.1;                 // 600 rpm
  double sigma_near = 0.01;              // m, below 1 m
  double sigma_relative = 0.01;          // fraction of the range beyond 1 m
  double dropout = 0.01;                 // probability that a beam has no return
  core::Pose2 mount{0.12, 0.0, 0.0};     // on the robot, ahead of its centre
  double height_m = 0.35;                // above the floor (the scene is the slice at this height)
};

// Counted, not logged.
struct LaserCounters {
  std::uint64_t scans = 0;
  std::uint64_t beams = 0;
  std::uint64_t dropouts = 0;
  std::uint64_t out_of_range = 0;
};

class LaserModel {
 public:
  LaserModel(const LaserParams& params, std::uint64_t seed);

  // Casts one scan from the robot at `robot` (world frame) against the segments and circles and fills out
  // (geometry, stamp, ranges). Returns nothing; never fails (a beam with no hit reads 0).
  void scan(const core::Pose2& robot, std::span<const Segment> segments, std::span<const Circle> circles,
            core::TimePoint stamp, core::LaserScan& out);

  const LaserParams& params() const { return params_; }
  const LaserCounters& counters() const { return counters_; }

 private:
  LaserParams params_;
  std::array<core::Vec2, core::kMaxBeams> beam_dirs_{};  // unit vectors in the laser frame (trig once)
  Rng rng_;
  LaserCounters counters_;
};

}  // namespace robogame::sim
