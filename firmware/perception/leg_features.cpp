#include "firmware/perception/leg_features.hpp"

#include "firmware/perception/leg_detector.hpp"

#include <algorithm>
#include <cmath>

namespace robogame::perception {

namespace {

// Radius of the algebraic (Kasa) circle through the points, and the RMS distance of the points from it.
// Solved in coordinates centred on the centroid so that the 3 x 3 normal equations stay well conditioned.
struct CircleFit {
  double radius = kMaxFittedRadius;
  double rms = 0.0;
};

CircleFit fit_circle(std::span<const ScanPoint> points, std::size_t first, std::size_t last,
                     core::Vec2 mean) {
  // Minimises sum (u^2 + v^2 + a u + b v + c)^2 over a, b, c.
  double suu = 0.0, suv = 0.0, svv = 0.0, su = 0.0, sv = 0.0;
  double suz = 0.0, svz = 0.0, sz = 0.0;
  const double n = static_cast<double>(last - first + 1);
  for (std::size_t i = first; i <= last; ++i) {
    const double u = points[i].position.x - mean.x;
    const double v = points[i].position.y - mean.y;
    const double z = u * u + v * v;
    suu += u * u;
    suv += u * v;
    svv += v * v;
    su += u;
    sv += v;
    suz += u * z;
    svz += v * z;
    sz += z;
  }
  // [suu suv su; suv svv sv; su sv n] [a b c]^T = -[suz svz sz]^T, by Cramer's rule.
  const double m[3][3] = {{suu, suv, su}, {suv, svv, sv}, {su, sv, n}};
  const double rhs[3] = {-suz, -svz, -sz};
  auto det3 = [](const double a[3][3]) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
           a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  const double det = det3(m);
  CircleFit fit;
  const double scale = suu + svv;
  if (!(std::abs(det) > 1e-12 * scale * scale * n) || last - first < 2) {
    return fit;  // collinear (or too few points): a straight run
  }
  double solution[3];
  for (int k = 0; k < 3; ++k) {
    double mk[3][3];
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        mk[r][c] = c == k ? rhs[r] : m[r][c];
      }
    }
    solution[k] = det3(mk) / det;
  }
  const double cu = -0.5 * solution[0];
  const double cv = -0.5 * solution[1];
  const double r2 = cu * cu + cv * cv - solution[2];
  if (!(r2 > 0.0)) {
    return fit;
  }
  const double radius = std::sqrt(r2);
  if (radius >= kMaxFittedRadius) {
    fit.radius = kMaxFittedRadius;
  } else {
    fit.radius = radius;
  }
  double sum_sq = 0.0;
  for (std::size_t i = first; i <= last; ++i) {
    const double du = points[i].position.x - mean.x - cu;
    const double dv = points[i].position.y - mean.y - cv;
    const double e = std::sqrt(du * du + dv * dv) - radius;
    sum_sq += e * e;
  }
  fit.rms = std::sqrt(sum_sq / n);
  return fit;
}

// RMS distance from the total-least-squares line through the centroid: the square root of the smaller
// eigenvalue of the points' covariance.
double line_rms(double cxx, double cxy, double cyy) {
  const double half_trace = 0.5 * (cxx + cyy);
  const double d = std::sqrt(std::max(0.0, 0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy));
  return std::sqrt(std::max(0.0, half_trace - d));
}

float jump_to(std::span<const ScanPoint> points, std::size_t inside, std::ptrdiff_t neighbour, int max_gap) {
  if (neighbour < 0 || static_cast<std::size_t>(neighbour) >= points.size()) {
    return static_cast<float>(kMaxJump);
  }
  const ScanPoint& p = points[static_cast<std::size_t>(neighbour)];
  const ScanPoint& q = points[inside];
  const int beams = std::abs(static_cast<int>(p.beam) - static_cast<int>(q.beam));
  if (beams > max_gap + 1) {
    return static_cast<float>(kMaxJump);  // beams without a return between: nothing seen close beside it
  }
  return static_cast<float>(std::clamp(static_cast<double>(p.range - q.range), -kMaxJump, kMaxJump));
}

}  // namespace

LegFeatures compute_leg_features(std::span<const ScanPoint> points, std::size_t first, std::size_t last,
                                 int max_gap_beams) {
  LegFeatures f{};
  const std::size_t count = last - first + 1;
  const double n = static_cast<double>(count);
  core::Vec2 sum;
  for (std::size_t i = first; i <= last; ++i) {
    sum += points[i].position;
  }
  const core::Vec2 mean = sum / n;
  double cxx = 0.0, cxy = 0.0, cyy = 0.0;
  for (std::size_t i = first; i <= last; ++i) {
    const core::Vec2 d = points[i].position - mean;
    cxx += d.x * d.x;
    cxy += d.x * d.y;
    cyy += d.y * d.y;
  }
  cxx /= n;
  cxy /= n;
  cyy /= n;

  double length = 0.0;
  double length_sq = 0.0;
  for (std::size_t i = first + 1; i <= last; ++i) {
    const double step = core::distance(points[i - 1].position, points[i].position);
    length += step;
    length_sq += step * step;
  }
  const double steps = n - 1.0;
  const double step_mean = count > 1 ? length / steps : 0.0;
  const double step_var = count > 1 ? std::max(0.0, length_sq / steps - step_mean * step_mean) : 0.0;

  double curvature = 0.0;
  for (std::size_t i = first + 1; i < last; ++i) {
    const core::Vec2 a = points[i - 1].position;
    const core::Vec2 b = points[i].position;
    const core::Vec2 c = points[i + 1].position;
    const double ab = core::distance(a, b);
    const double bc = core::distance(b, c);
    const double ca = core::distance(c, a);
    const double denominator = ab * bc * ca;
    if (denominator > 1e-12) {
      curvature += 2.0 * std::abs((b - a).cross(c - a)) / denominator;
    }
  }
  const double triples = count > 2 ? n - 2.0 : 1.0;

  const CircleFit circle = fit_circle(points, first, last, mean);
  const InscribedAngleStats iav = inscribed_angle_stats(points, first, last, 1 << 30);

  auto set = [&f](LegFeature which, double value) {
    f[static_cast<std::size_t>(which)] = static_cast<float>(value);
  };
  set(LegFeature::kPointCount, n);
  set(LegFeature::kWidth, core::distance(points[first].position, points[last].position));
  set(LegFeature::kLinearity, line_rms(cxx, cxy, cyy));
  set(LegFeature::kCircularity, circle.rms);
  set(LegFeature::kRadius, circle.radius);
  set(LegFeature::kBoundaryLength, length);
  set(LegFeature::kBoundaryRegularity, std::sqrt(step_var));
  set(LegFeature::kMeanCurvature, curvature / triples);
  set(LegFeature::kArcMean, iav.valid ? iav.mean : 0.0);
  set(LegFeature::kArcStd, iav.valid ? iav.stddev : 0.0);
  f[static_cast<std::size_t>(LegFeature::kJumpBefore)] =
      jump_to(points, first, static_cast<std::ptrdiff_t>(first) - 1, max_gap_beams);
  f[static_cast<std::size_t>(LegFeature::kJumpAfter)] =
      jump_to(points, last, static_cast<std::ptrdiff_t>(last) + 1, max_gap_beams);
  set(LegFeature::kRange, mean.norm());
  set(LegFeature::kSpread, std::sqrt(cxx + cyy));
  double nearest_sq = kMaxJump * kMaxJump;
  double clearance_sq = kMaxJump * kMaxJump;
  const std::size_t from = first > kContextReturns ? first - kContextReturns : 0;
  const std::size_t to = std::min(points.size(), last + 1 + kContextReturns);
  for (std::size_t i = from; i < to; ++i) {
    if (i >= first && i <= last) {
      continue;
    }
    const double d_sq = (points[i].position - mean).squared_norm();
    nearest_sq = std::min(nearest_sq, d_sq);
    if (d_sq > kClearanceFrom * kClearanceFrom) {
      clearance_sq = std::min(clearance_sq, d_sq);
    }
  }
  set(LegFeature::kNearestReturn, std::sqrt(nearest_sq));
  set(LegFeature::kClearance, std::sqrt(clearance_sq));
  return f;
}

}  // namespace robogame::perception
