#include "firmware/perception/scan_matcher.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "firmware/core/angles.hpp"

namespace robogame::perception {
namespace {

// atan2 within 2e-5 rad (a tenth of a millibeam at the URG-04LX's 6 mrad), several times cheaper than
// std::atan2: the bearing of every matched point is taken in every iteration.
double fast_atan2(double y, double x) {
  const double ax = std::fabs(x);
  const double ay = std::fabs(y);
  if (ax == 0.0 && ay == 0.0) {
    return 0.0;
  }
  const bool steep = ay > ax;
  const double z = steep ? ax / ay : ay / ax;
  const double z2 = z * z;
  double a = z * (0.9998660 + z2 * (-0.3302995 + z2 * (0.1801410 + z2 * (-0.0851330 + z2 * 0.0208351))));
  if (steep) {
    a = core::kPi / 2.0 - a;
  }
  if (x < 0.0) {
    a = core::kPi - a;
  }
  return y < 0.0 ? -a : a;
}

constexpr int kMaxNormalNeighbours = 16;  // on each side (the configuration's upper bound)

bool usable_range(const core::LaserScan& scan, std::size_t i, double max_range) {
  const float r = scan.ranges[i];
  return scan.echo(i) && static_cast<double>(r) <= max_range && r > 0.0F;
}

}  // namespace

const char* to_string(MatchStatus status) {
  switch (status) {
    case MatchStatus::kNoReference:
      return "no-reference";
    case MatchStatus::kMatched:
      return "matched";
    case MatchStatus::kDegenerate:
      return "degenerate";
    case MatchStatus::kPredicted:
      return "predicted";
  }
  return "?";
}

ScanMatcher::ScanMatcher(const ScanMatcherParams& params) {
  reset(params);
}

void ScanMatcher::reset(const ScanMatcherParams& params) {
  params_ = params;
  have_reference_ = false;
  velocity_x_ = 0.0;
  velocity_y_ = 0.0;
  velocity_turn_ = 0.0;
}

void ScanMatcher::set_reference(const core::LaserScan& scan) {
  const int n = static_cast<int>(scan.count);
  for (int i = 0; i < n; ++i) {
    scan_valid_[static_cast<std::size_t>(i)] =
        usable_range(scan, static_cast<std::size_t>(i), params_.max_range);
    if (scan_valid_[static_cast<std::size_t>(i)]) {
      const double r = scan.ranges[static_cast<std::size_t>(i)];
      scan_points_[static_cast<std::size_t>(i)] = {r * trig_.cos_of(static_cast<std::size_t>(i)),
                                                   r * trig_.sin_of(static_cast<std::size_t>(i))};
    }
  }
  const int k = std::clamp(params_.normal_neighbours, 1, kMaxNormalNeighbours);
  for (int i = 0; i < n; ++i) {
    ReferenceBeam& ref = reference_[static_cast<std::size_t>(i)];
    ref.usable = false;
    if (!scan_valid_[static_cast<std::size_t>(i)]) {
      continue;
    }
    const core::Vec2 p = scan_points_[static_cast<std::size_t>(i)];
    const double range = scan.ranges[static_cast<std::size_t>(i)];
    // The neighbours on the same surface, walking out on each side: consecutive returns that join and
    // stay within normal_radius of this one (a wall beside the robot has returns 5 mm apart with 10 mm of
    // noise: a few beams alone give no direction).
    core::Vec2 sum = p;
    int count = 1;
    std::array<core::Vec2, 2 * kMaxNormalNeighbours + 1> near{};
    near[0] = p;
    const double jump = params_.normal_max_jump + 0.03 * range;
    const double jump2 = jump * jump;  // squared distances: hypot was most of the matcher's time
    const double radius2 = params_.normal_radius * params_.normal_radius;
    for (const int side : {-1, 1}) {
      core::Vec2 last = p;
      for (int step = 1; step <= k; ++step) {
        const int j = i + side * step;
        if (j < 0 || j >= n || !scan_valid_[static_cast<std::size_t>(j)]) {
          break;
        }
        const core::Vec2 q = scan_points_[static_cast<std::size_t>(j)];
        const core::Vec2 from_last = q - last;
        const core::Vec2 from_p = q - p;
        if (from_last.dot(from_last) > jump2 || from_p.dot(from_p) > radius2) {
          break;
        }
        near[static_cast<std::size_t>(count++)] = q;
        sum += q;
        last = q;
      }
    }
    if (count < 3) {
      continue;
    }
    const core::Vec2 mean = sum / static_cast<double>(count);
    double sxx = 0.0;
    double sxy = 0.0;
    double syy = 0.0;
    for (int m = 0; m < count; ++m) {
      const core::Vec2 d = near[static_cast<std::size_t>(m)] - mean;
      sxx += d.x * d.x;
      sxy += d.x * d.y;
      syy += d.y * d.y;
    }
    // Eigen decomposition of the 2 x 2 scatter: the line runs along the larger eigenvector.
    const double half_trace = 0.5 * (sxx + syy);
    const double root = std::sqrt(std::max(0.0, 0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy));
    const double large = half_trace + root;
    const double small = half_trace - root;
    // A line: the spread across it within the laser's noise (normal_max_spread, plus 1 % of the range as
    // the URG-04LX's noise grows beyond 1 m) and well below the spread along it (not a corner).
    const double across = std::sqrt(std::max(0.0, small) / static_cast<double>(count));
    const double along = std::sqrt(large / static_cast<double>(count));
    if (large <= 1e-12 || across > params_.normal_max_spread + 0.01 * range ||
        across > params_.normal_max_flatness * along) {
      continue;
    }
    // The normal is the smaller eigenvalue's eigenvector, from whichever row of (S - small I) is larger.
    core::Vec2 normal = std::fabs(sxx - small) >= std::fabs(syy - small) ? core::Vec2{-sxy, sxx - small}
                                                                         : core::Vec2{syy - small, -sxy};
    const double length = std::sqrt(normal.dot(normal));
    if (length <= 1e-12) {
      continue;
    }
    ref.point = p;
    ref.normal = normal / length;
    ref.usable = true;
  }
  have_reference_ = true;
  latest_stamp_ = scan.stamp;
  key_to_latest_ = {};
  reference_angle_min_ = scan.angle_min;
  reference_increment_ = scan.angle_increment;
  reference_count_ = scan.count;
}

void ScanMatcher::exclude(std::span<const core::Vec2> places) {
  if (!have_reference_) {
    return;
  }
  const double radius = params_.exclusion_radius;
  const int n = static_cast<int>(reference_count_);
  for (const core::Vec2 place : places) {
    const core::Vec2 c = key_to_latest_.transform(place);  // into the reference's (keyframe's) frame
    const double d = c.norm();
    // The beams that can see within `radius` of c.
    const double half = d <= radius ? core::kPi : std::asin(radius / d);
    const double bearing = std::atan2(c.y, c.x);
    const int first = std::max(
        0, static_cast<int>(std::floor((bearing - half - reference_angle_min_) / reference_increment_)));
    const int last = std::min(
        n - 1, static_cast<int>(std::ceil((bearing + half - reference_angle_min_) / reference_increment_)));
    for (int i = first; i <= last; ++i) {
      ReferenceBeam& ref = reference_[static_cast<std::size_t>(i)];
      if (ref.usable && core::distance(ref.point, c) < radius) {
        ref.usable = false;
      }
    }
  }
}

core::Pose2 ScanMatcher::prediction(double dt) const {
  return {velocity_x_ * dt, velocity_y_ * dt, velocity_turn_ * dt};
}

MotionEstimate ScanMatcher::predicted(MotionEstimate e, double dt) {
  e.status = MatchStatus::kPredicted;
  e.motion = prediction(dt);
  velocity_x_ *= params_.prediction_decay;
  velocity_y_ *= params_.prediction_decay;
  velocity_turn_ *= params_.prediction_decay;
  return e;
}

MotionEstimate ScanMatcher::match(const core::LaserScan& scan) {
  MotionEstimate e;
  if (!trig_.prepare(scan)) {
    have_reference_ = false;
    velocity_x_ = velocity_y_ = velocity_turn_ = 0.0;
    return e;
  }
  const double dt = have_reference_ ? core::to_seconds(scan.stamp - latest_stamp_) : 0.0;
  if (!have_reference_ || !(dt > 0.0) || dt > params_.max_interval) {
    velocity_x_ = velocity_y_ = velocity_turn_ = 0.0;
    if (have_reference_ && !(dt > 0.0)) {
      have_reference_ = false;  // time went backwards: this scan cannot follow the reference
      return e;
    }
    set_reference(scan);
    return e;
  }

  // This scan's returns to match: every beam_stride-th usable one.
  const std::size_t stride = static_cast<std::size_t>(std::max(1, params_.beam_stride));
  int points = 0;
  for (std::size_t i = 0; i < scan.count; i += stride) {
    if (usable_range(scan, i, params_.max_range)) {
      const double r = scan.ranges[i];
      scan_ranges_[static_cast<std::size_t>(points)] = r;
      scan_points_[static_cast<std::size_t>(points++)] = {r * trig_.cos_of(i), r * trig_.sin_of(i)};
    }
  }
  e.points = points;

  // Everything below is in the reference's frame: the previous scan's pose there, moved on by the
  // prediction, is the prior.
  const core::Pose2 prior = key_to_latest_.compose(prediction(dt));
  Eigen::Vector3d x(prior.position.x, prior.position.y, prior.heading);
  const Eigen::Vector3d x0 = x;
  const double huber = params_.huber_delta;
  const Eigen::Matrix3d prior_information =
      Eigen::Vector3d(1.0 / (params_.prior_sigma_translation * params_.prior_sigma_translation),
                      1.0 / (params_.prior_sigma_translation * params_.prior_sigma_translation),
                      1.0 / (params_.prior_sigma_rotation * params_.prior_sigma_rotation))
          .asDiagonal();
  const int iterations = std::max(1, params_.iterations);
  const int shrink = std::max(1, params_.shrink_iterations);
  const int window = std::max(0, params_.search_beams);
  const int n_ref = static_cast<int>(reference_count_);
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  double weight_sum = 0.0;
  double squared_sum = 0.0;
  double range_sum = 0.0;
  int inliers = 0;
  for (int it = 0; it < iterations; ++it) {
    const double share = std::min(1.0, static_cast<double>(it) / static_cast<double>(shrink));
    const double gate = params_.initial_gate + (params_.final_gate - params_.initial_gate) * share;
    const double gate2 = gate * gate;
    const double c = std::cos(x(2));
    const double s = std::sin(x(2));
    h.setZero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    weight_sum = 0.0;
    squared_sum = 0.0;
    range_sum = 0.0;
    inliers = 0;
    for (int m = 0; m < points; ++m) {
      const core::Vec2 p = scan_points_[static_cast<std::size_t>(m)];
      const core::Vec2 rotated{c * p.x - s * p.y, s * p.x + c * p.y};
      const core::Vec2 q{rotated.x + x(0), rotated.y + x(1)};
      const double index = (fast_atan2(q.y, q.x) - reference_angle_min_) / reference_increment_;
      if (index < -window - 1.0 || index > n_ref + window) {
        continue;  // outside the reference's view
      }
      const int centre = static_cast<int>(index + 0.5);  // off by one below 0 only, inside the window
      const ReferenceBeam* best = nullptr;
      double best2 = gate2;
      for (int j = std::max(0, centre - window); j <= std::min(n_ref - 1, centre + window); ++j) {
        const ReferenceBeam& ref = reference_[static_cast<std::size_t>(j)];
        if (!ref.usable) {
          continue;
        }
        const core::Vec2 d = q - ref.point;
        const double d2 = d.dot(d);
        if (d2 < best2) {
          best2 = d2;
          best = &ref;
        }
      }
      if (best == nullptr) {
        continue;
      }
      const double residual = best->normal.dot(q - best->point);
      // The laser's noise grows with the range beyond range_noise_from (1 % of the range for the
      // URG-04LX): a far pair weighs less, and its Huber threshold is that much wider.
      const double noise =
          std::max(1.0, scan_ranges_[static_cast<std::size_t>(m)] / params_.range_noise_from);
      const double magnitude = std::fabs(residual) / noise;
      const double w = (magnitude <= huber ? 1.0 : huber / magnitude) / (noise * noise);
      const Eigen::Vector3d jac(best->normal.x, best->normal.y,
                                best->normal.x * -rotated.y + best->normal.y * rotated.x);
      h.noalias() += w * jac * jac.transpose();
      g += w * residual * jac;
      weight_sum += w;
      squared_sum += residual * residual;
      range_sum += scan_ranges_[static_cast<std::size_t>(m)];
      ++inliers;
    }
    e.iterations = it + 1;
    if (inliers < 3) {
      break;
    }
    // Minimises sum w e^2 / huber^2 + (x - x0)' P (x - x0): the scan's residuals in units of their scale.
    const double scale = 1.0 / (huber * huber);
    const Eigen::Matrix3d a = scale * h + prior_information;
    const Eigen::Vector3d b = -(scale * g + prior_information * (x - x0));
    const Eigen::Vector3d step = a.ldlt().solve(b);
    if (!step.allFinite()) {
      break;
    }
    x += step;
    if (share >= 1.0 && std::fabs(step(0)) < 1e-5 && std::fabs(step(1)) < 1e-5 && std::fabs(step(2)) < 1e-5) {
      break;
    }
  }
  e.inliers = inliers;
  e.inlier_share = points > 0 ? static_cast<double>(inliers) / static_cast<double>(points) : 0.0;
  e.rms_residual = inliers > 0 ? std::sqrt(squared_sum / static_cast<double>(inliers)) : 0.0;
  if (inliers >= 3 && weight_sum > 0.0) {
    // Rotation in metres at the mean range, so that the three directions compare; per unit of weight.
    const double length = std::max(0.1, range_sum / static_cast<double>(inliers));
    const Eigen::Vector3d units(1.0, 1.0, 1.0 / length);
    const Eigen::Matrix3d normalised = units.asDiagonal() * h * units.asDiagonal() / weight_sum;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(normalised);
    e.constraint = std::max(0.0, eigen.eigenvalues()(0));
    if (e.constraint < params_.min_constraint) {
      // The weakest direction is the scan's noise (the returns slide along a corridor's walls): the
      // prior's value there, the scan's in the others.
      const Eigen::Vector3d weakest = eigen.eigenvectors().col(0);
      Eigen::Vector3d change = (x - x0).cwiseQuotient(units);
      change -= weakest * weakest.dot(change);
      x = x0 + change.cwiseProduct(units);
    }
  }
  const core::Pose2 key_to_scan{x(0), x(1), core::wrap_angle(x(2))};
  e.motion = key_to_latest_.relative(key_to_scan);

  const bool poor = inliers < params_.min_inliers || e.inlier_share < params_.min_inlier_share ||
                    e.rms_residual > params_.max_rms_residual || !x.allFinite();
  const bool implausible = e.motion.position.norm() > params_.max_speed * dt ||
                           std::fabs(e.motion.heading) > params_.max_turn_rate * dt;
  if (poor || implausible) {
    e = predicted(e, dt);
    set_reference(scan);  // the reference no longer matches: start over from this scan
    return e;
  }
  e.status = e.constraint < params_.min_constraint ? MatchStatus::kDegenerate : MatchStatus::kMatched;
  velocity_x_ = e.motion.position.x / dt;
  velocity_y_ = e.motion.position.y / dt;
  velocity_turn_ = e.motion.heading / dt;
  if (key_to_scan.position.norm() > params_.keyframe_distance ||
      std::fabs(key_to_scan.heading) > params_.keyframe_angle) {
    set_reference(scan);
  } else {
    key_to_latest_ = key_to_scan;
    latest_stamp_ = scan.stamp;
  }
  return e;
}

}  // namespace robogame::perception
