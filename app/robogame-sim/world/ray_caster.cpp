#include "app/robogame-sim/world/ray_caster.hpp"

#include <cmath>
#include <limits>

namespace robogame::sim {

namespace {

double hit_circle(const Circle& c, core::Vec2 origin, core::Vec2 dir) {
  // |origin + t dir - centre|^2 = r^2 with |dir| = 1: t^2 + 2 b t + k = 0.
  const core::Vec2 oc = origin - c.centre;
  const double b = oc.dot(dir);
  const double k = oc.squared_norm() - c.radius * c.radius;
  const double disc = b * b - k;
  if (disc < 0.0) {
    return std::numeric_limits<double>::infinity();
  }
  const double root = std::sqrt(disc);
  const double t0 = -b - root;
  if (t0 > 0.0) {
    return t0;
  }
  const double t1 = -b + root;  // origin inside the circle: the far side
  return t1 > 0.0 ? t1 : std::numeric_limits<double>::infinity();
}

double hit_segment(const LineSegment& s, core::Vec2 origin, core::Vec2 dir) {
  const core::Vec2 e = s.b - s.a;
  const double denom = dir.cross(e);
  if (std::abs(denom) < 1e-12) {
    return std::numeric_limits<double>::infinity();  // parallel
  }
  const core::Vec2 w = s.a - origin;
  const double t = w.cross(e) / denom;
  const double u = w.cross(dir) / denom;
  if (t > 0.0 && u >= 0.0 && u <= 1.0) {
    return t;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

double cast_ray(const Scene& scene, core::Vec2 origin, core::Vec2 dir) {
  double best = std::numeric_limits<double>::infinity();
  for (const Circle& c : scene.circles) {
    best = std::min(best, hit_circle(c, origin, dir));
  }
  for (const LineSegment& s : scene.segments) {
    best = std::min(best, hit_segment(s, origin, dir));
  }
  return best;
}

bool RayCaster::scan(const Scene& scene, const core::Pose2& laser_pose, core::TimePoint stamp,
                     core::LaserScan& out) {
  if (model_.beams > core::kMaxBeams) {
    return false;
  }
  std::normal_distribution<double> noise(0.0, model_.range_noise_sigma);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  out.stamp = stamp;
  out.angle_min = model_.angle_min;
  out.angle_increment = model_.angle_increment;
  out.range_min = model_.range_min;
  out.range_max = model_.range_max;
  out.count = model_.beams;
  for (std::size_t i = 0; i < model_.beams; ++i) {
    const double a = laser_pose.heading + out.angle_of(i);
    const double d = cast_ray(scene, laser_pose.position, core::unit_vector(a));
    const double noisy = d + (model_.range_noise_sigma > 0.0 ? noise(rng_) : 0.0);
    const bool dropped = model_.dropout_probability > 0.0 && uniform(rng_) < model_.dropout_probability;
    if (dropped || !std::isfinite(d) || noisy > model_.range_max || noisy < model_.range_min) {
      out.ranges[i] = 0.0F;
    } else {
      out.ranges[i] = static_cast<float>(noisy);
    }
  }
  return true;
}

}  // namespace robogame::sim
