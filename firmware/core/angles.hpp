#pragma once

#include <cmath>
#include <numbers>

namespace robogame::core {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

constexpr double deg_to_rad(double deg) {
  return deg * kPi / 180.0;
}
constexpr double rad_to_deg(double rad) {
  return rad * 180.0 / kPi;
}

// Wraps an angle to [-pi, pi). Returns the wrapped angle; a non-finite input is returned unchanged so that
// the caller's own finiteness check sees it.
inline double wrap_angle(double a) {
  if (!std::isfinite(a)) {
    return a;
  }
  double w = std::fmod(a + kPi, kTwoPi);
  if (w < 0.0) {
    w += kTwoPi;
  }
  return w - kPi;
}

// Signed smallest difference a - b, in [-pi, pi).
inline double angle_difference(double a, double b) {
  return wrap_angle(a - b);
}

}  // namespace robogame::core
