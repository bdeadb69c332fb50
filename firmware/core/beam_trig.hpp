#pragma once
// Cosine and sine of every beam angle of a scan geometry, recomputed only when the geometry changes: the
// trigonometry would otherwise be the most expensive part of handling a scan. Shared by perception (points
// of the leg detector) and the controller (obstacle points for the safety envelope).

#include <array>
#include <cmath>
#include <cstddef>

#include "firmware/core/laser_scan.hpp"

namespace robogame::core {

class BeamTrigTable {
 public:
  // Makes the table match the scan's geometry. Returns false (table unchanged) when the geometry is bad:
  // no beams, more than kMaxBeams, or a non-finite or non-positive increment.
  bool prepare(const LaserScan& scan) {
    if (scan.count == 0 || scan.count > kMaxBeams || !std::isfinite(scan.angle_min) ||
        !std::isfinite(scan.angle_increment) || scan.angle_increment <= 0.0) {
      return false;
    }
    if (scan.count == count_ && scan.angle_min == angle_min_ && scan.angle_increment == angle_increment_) {
      return true;
    }
    for (std::size_t i = 0; i < scan.count; ++i) {
      const double a = scan.angle_of(i);
      cos_[i] = std::cos(a);
      sin_[i] = std::sin(a);
    }
    count_ = scan.count;
    angle_min_ = scan.angle_min;
    angle_increment_ = scan.angle_increment;
    return true;
  }
  double cos_of(std::size_t beam) const { return cos_[beam]; }
  double sin_of(std::size_t beam) const { return sin_[beam]; }
  // Beams the table was prepared for (0 before the first successful prepare()).
  std::size_t count() const { return count_; }

 private:
  double angle_min_ = 0.0;
  double angle_increment_ = 0.0;
  std::size_t count_ = 0;
  std::array<double, kMaxBeams> cos_{};
  std::array<double, kMaxBeams> sin_{};
};

}  // namespace robogame::core
