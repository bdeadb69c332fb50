#include "firmware/field/potential_field.hpp"

#include <algorithm>
#include <cmath>

namespace robogame::field {

namespace {
double lerp(double a, double b, double t) {
  return a + (b - a) * t;
}
}  // namespace

GaussianSet interpolate(const FieldParams& params, double psi) {
  const double t = std::isfinite(psi) ? std::clamp(psi, 0.0, 1.0) : 0.5;
  GaussianSet out{};
  for (std::size_t k = 0; k < kGaussians; ++k) {
    const Gaussian& a = params.psi0[k];
    const Gaussian& b = params.psi1[k];
    out[k].weight = lerp(a.weight, b.weight, t);
    out[k].mean = {lerp(a.mean.x, b.mean.x, t), lerp(a.mean.y, b.mean.y, t)};
    out[k].sigma_along = lerp(a.sigma_along, b.sigma_along, t);
    out[k].sigma_across = lerp(a.sigma_across, b.sigma_across, t);
  }
  return out;
}

FieldSample evaluate(const GaussianSet& set, const core::Pose2& person, core::Vec2 x) {
  // Work in the person's frame, where every covariance is diagonal, then turn the gradient back.
  const core::Vec2 local = person.inverse_transform(x);
  FieldSample s;
  core::Vec2 g_local;
  for (const Gaussian& k : set) {
    const core::Vec2 d = local - k.mean;
    const double ia = 1.0 / (k.sigma_along * k.sigma_along);
    const double ic = 1.0 / (k.sigma_across * k.sigma_across);
    const double e = std::exp(-0.5 * (d.x * d.x * ia + d.y * d.y * ic));
    s.value += k.weight * e;
    // d/dx of c exp(-q/2) = -c e S^-1 d
    g_local += core::Vec2{-k.weight * e * d.x * ia, -k.weight * e * d.y * ic};
  }
  s.gradient = core::rotate(g_local, person.heading);
  return s;
}

core::Vec2 velocity(const FieldParams& params, const GaussianSet& set, const core::Pose2& person,
                    core::Vec2 x) {
  const FieldSample s = evaluate(set, person, x);
  core::Vec2 v = s.gradient * (-params.gain);
  if (!std::isfinite(v.x) || !std::isfinite(v.y)) {
    return {};
  }
  const double speed = v.norm();
  if (speed > params.max_speed && speed > 0.0) {
    v *= params.max_speed / speed;
  }
  return v;
}

bool sample_grid(const GaussianSet& set, const core::Pose2& person, core::Vec2 origin, double step,
                 std::size_t nx, std::size_t ny, std::span<double> out) {
  if (!(step > 0.0) || nx == 0 || ny == 0 || out.size() / nx < ny) {
    return false;
  }
  for (std::size_t iy = 0; iy < ny; ++iy) {
    for (std::size_t ix = 0; ix < nx; ++ix) {
      const core::Vec2 p =
          origin + core::Vec2{static_cast<double>(ix) * step, static_cast<double>(iy) * step};
      out[iy * nx + ix] = evaluate(set, person, p).value;
    }
  }
  return true;
}

}  // namespace robogame::field
