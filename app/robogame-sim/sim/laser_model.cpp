#include "app/robogame-sim/sim/laser_model.hpp"

#include <algorithm>
#include <cmath>

namespace robogame::sim {

LaserModel::LaserModel(const LaserParams& params, std::uint64_t seed) : params_(params), rng_(seed) {
  params_.steps = static_cast<std::uint16_t>(std::min<std::size_t>(params_.steps, core::kMaxBeams));
  for (std::size_t i = 0; i < params_.steps; ++i) {
    beam_dirs_[i] = core::unit_vector(params_.angle_min + static_cast<double>(i) * params_.angle_increment);
  }
}

void LaserModel::scan(const core::Pose2& robot, std::span<const Segment> segments,
                      std::span<const Circle> circles, core::TimePoint stamp, core::LaserScan& out) {
  const core::Pose2 laser = robot.compose(params_.mount);
  out.stamp = stamp;
  out.angle_min = params_.angle_min;
  out.angle_increment = params_.angle_increment;
  out.range_min = static_cast<float>(params_.range_min);
  out.range_max = static_cast<float>(params_.range_max);
  out.count = params_.steps;
  ++counters_.scans;
  const double c = std::cos(laser.heading);
  const double s = std::sin(laser.heading);
  for (std::size_t i = 0; i < params_.steps; ++i) {
    const core::Vec2 u = beam_dirs_[i];
    const core::Vec2 dir{c * u.x - s * u.y, s * u.x + c * u.y};
    const double hit = ray_cast(laser.position, dir, segments, circles);
    ++counters_.beams;
    float value = 0.0F;
    if (hit <= params_.range_max) {
      const double sigma = hit < 1.0 ? params_.sigma_near : params_.sigma_relative * hit;
      const double noisy = hit + rng_.normal(sigma);
      if (rng_.chance(params_.dropout)) {
        ++counters_.dropouts;
      } else if (noisy >= params_.range_min && noisy <= params_.range_max) {
        value = static_cast<float>(noisy);
      } else {
        ++counters_.out_of_range;
      }
    } else {
      ++counters_.out_of_range;
    }
    out.ranges[i] = value;
  }
}

}  // namespace robogame::sim
