#pragma once
// A 2D laser ray caster over circles (legs, posts) and line segments (walls, furniture edges), with the
// URG-04LX's geometry by default, Gaussian range noise and random dropouts from a seeded generator, so a
// simulated scan is reproducible bit for bit from its seed.

#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "firmware/core/laser_scan.hpp"
#include "firmware/core/pose2.hpp"
#include "firmware/core/vec2.hpp"

namespace robogame::sim {

struct Circle {
  core::Vec2 centre;
  double radius = 0.06;
};

struct LineSegment {
  core::Vec2 a;
  core::Vec2 b;
};

// Everything a ray can hit, in the world frame.
struct Scene {
  std::vector<Circle> circles;
  std::vector<LineSegment> segments;
  void clear() {
    circles.clear();
    segments.clear();
  }
};

struct LaserModel {
  std::uint16_t beams = 682;            // URG-04LX: 682 steps
  double angle_min = -2.08621;          // rad
  double angle_increment = 0.00613592;  // rad (0.3515625 deg)
  float range_min = 0.02F;              // m
  float range_max = 5.6F;               // m
  double range_noise_sigma = 0.01;      // m, Gaussian
  double dropout_probability = 0.0;     // per beam: the return is lost (reported as no return)
};

// Distance along the ray from `origin` in unit direction `dir` to the first hit, or +inf.
double cast_ray(const Scene& scene, core::Vec2 origin, core::Vec2 dir);

class RayCaster {
 public:
  explicit RayCaster(const LaserModel& model = {}, std::uint64_t seed = 1) : model_(model), rng_(seed) {}

  // Fills `scan` with the view of `scene` from a laser at `laser_pose` (world frame) stamped `stamp`.
  // Beams without a hit within range_max, and dropped beams, hold 0 (no return). Returns false (scan
  // untouched) when the model has more beams than core::kMaxBeams.
  bool scan(const Scene& scene, const core::Pose2& laser_pose, core::TimePoint stamp, core::LaserScan& out);

  const LaserModel& model() const { return model_; }

 private:
  LaserModel model_;
  std::mt19937_64 rng_;
};

}  // namespace robogame::sim
