#pragma once
// One laser scan as the core sees it, whatever delivered it (URG driver, recording, simulator). Fixed
// capacity so that a scan can live in a static buffer and be handed to the core by reference.

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/core/time.hpp"

namespace robogame::core {

// Enough for the URG-04LX (682 or 726 steps) and the 768-beam recordings in the data set.
inline constexpr std::size_t kMaxBeams = 1088;

struct LaserScan {
  TimePoint stamp{};             // host monotonic time of the scan's middle, mapped from the sensor clock
  double angle_min = 0.0;        // radians, counter-clockwise, 0 = straight ahead
  double angle_increment = 0.0;  // radians per beam
  float range_min = 0.02F;       // metres: below this a value is an error code, not a distance
  float range_max = 5.6F;        // metres
  std::uint16_t count = 0;       // beams used in `ranges`
  // Metres; a beam without a valid return holds 0 (no return) and is skipped by consumers.
  std::array<float, kMaxBeams> ranges{};

  double angle_of(std::size_t i) const { return angle_min + static_cast<double>(i) * angle_increment; }
  bool valid(std::size_t i) const { return ranges[i] >= range_min && ranges[i] <= range_max; }
  // A return the scanner measured: NaN fails both comparisons, +inf the second, and exactly range_max is
  // how some drivers write "no echo" (outdoors a row of them would be an arc of points that is not there).
  bool echo(std::size_t i) const { return ranges[i] >= range_min && ranges[i] < range_max; }
};

}  // namespace robogame::core
