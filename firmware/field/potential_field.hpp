#pragma once
// The person-centred potential field of the paper (section 3.3): four Gaussians, one negated, whose means
// and covariances turn with the person's heading and are interpolated linearly between a PSI = 0 and a
// PSI = 1 parameter set. The robot descends the field: velocity = -gain * grad f, saturated.
//
//   f(x) = sum_k c_k exp(-1/2 (x - mu_k)^T S_k^-1 (x - mu_k)),  mu_k = p + R(theta) m_k,
//   S_k = R(theta) diag(s_along^2, s_across^2) R(theta)^T.

#include <array>
#include <cstddef>
#include <span>

#include "firmware/core/pose2.hpp"
#include "firmware/core/vec2.hpp"

namespace robogame::field {

// One Gaussian in the person's frame (x forward, y left).
struct Gaussian {
  double weight = 0.0;        // c_k; negative for the attracting term
  core::Vec2 mean;            // m_k, metres in the person's frame
  double sigma_along = 0.5;   // metres along the person's heading
  double sigma_across = 0.5;  // metres across it
};

inline constexpr std::size_t kGaussians = 4;
using GaussianSet = std::array<Gaussian, kGaussians>;

struct FieldParams {
  // Unskilled player (PSI = 0): the minimum lies right in front of the person, within hand reach.
  GaussianSet psi0 = {{
      {1.0, {0.0, 0.0}, 0.20, 0.20},    // the body: keeps the robot off the person
      {0.2, {0.25, 0.0}, 0.30, 0.30},   // the reach zone: barely repelling for a beginner
      {0.6, {-0.8, 0.0}, 0.60, 0.90},   // behind the person: the robot stays in their view
      {-1.0, {0.45, 0.0}, 0.90, 0.90},  // the attractor (negated); minimum of the sum at 0.76 m
  }};
  // Skilled player (PSI = 1): the minimum lies about 2 m in front, out of reach.
  GaussianSet psi1 = {{
      {1.0, {0.0, 0.0}, 0.35, 0.35},
      {1.5, {0.6, 0.0}, 0.60, 0.60},  // the reach zone now repels strongly
      {0.6, {-0.8, 0.0}, 0.60, 0.90},
      {-1.0, {1.6, 0.0}, 1.00, 1.20},  // minimum of the sum at 2.0 m
  }};
  double gain = 1.5;       // (m/s) per unit of gradient
  double max_speed = 0.6;  // m/s, saturation of the field's velocity (the motion limits apply after)
};

// The parameter set for psi (clamped to [0, 1]), interpolated linearly. Returns the set; never fails.
GaussianSet interpolate(const FieldParams& params, double psi);

struct FieldSample {
  double value = 0.0;
  core::Vec2 gradient;
};

// Value and analytic gradient at point x for a person at `person` (position and heading, any frame; x in
// the same frame). Returns them; non-finite inputs give non-finite outputs (the caller checks).
FieldSample evaluate(const GaussianSet& set, const core::Pose2& person, core::Vec2 x);

// Velocity (same frame as x) of the robot at x: -gain * grad f, saturated to max_speed. Returns a zero
// vector when the gradient is not finite.
core::Vec2 velocity(const FieldParams& params, const GaussianSet& set, const core::Pose2& person,
                    core::Vec2 x);

// Samples f on a grid for figures: out[iy * nx + ix] = f(origin + (ix * step, iy * step)). Returns false
// (out untouched) when out is smaller than nx * ny or step is not positive.
bool sample_grid(const GaussianSet& set, const core::Pose2& person, core::Vec2 origin, double step,
                 std::size_t nx, std::size_t ny, std::span<double> out);

}  // namespace robogame::field
