#pragma once
// Where a tracked person's two legs are relative to the body centre, so that one seen leg still gives the
// centre. The centre is the midpoint of the legs, so one vector describes both: leg A = centre + d,
// leg B = centre - d. In the body frame (x along the heading) d = (swing, half_width): the lateral half
// distance between the legs changes slowly, the fore-aft swing oscillates with the gait, one step per
// step_length walked, i.e. at pi * speed / step_length rad/s. The swing and its rate are a two-state Kalman
// filter with that harmonic motion; the half width is smoothed. Both are only measured when both legs are
// seen. Which seen leg is A is decided by continuity with the prediction, so no left/right labels (and no
// exact heading) are needed. Eigen fixed-size matrices only: nothing allocates.

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "firmware/core/angles.hpp"
#include "firmware/core/vec2.hpp"
#include "firmware/perception/params.hpp"

namespace robogame::perception {

class LegPairModel {
 public:
  // Forgets everything: no pair seen, swing 0, half width `p.half_width`. Never fails.
  void reset(const GaitModelParams& p) {
    x_.setZero();
    P_.setZero();
    P_(0, 0) = p.initial_swing_sigma * p.initial_swing_sigma;
    P_(1, 1) = (p.initial_swing_sigma * kOmegaScale) * (p.initial_swing_sigma * kOmegaScale);
    half_width_ = p.half_width;
    pairs_ = 0;
  }

  // Advances the swing by dt seconds of walking at `speed` m/s. A dt <= 0 is a no-op.
  void predict(double dt, double speed, const GaitModelParams& p) {
    if (!(dt > 0.0)) {
      return;
    }
    const double omega = kPi * std::max(speed, 0.0) / p.step_length;
    const double c = std::cos(omega * dt);
    const double s = std::sin(omega * dt);
    Eigen::Matrix2d F;
    // sin(omega dt) / omega tends to dt as the person stops.
    F << c, omega > 1e-6 ? s / omega : dt, -omega * s, c;
    const double q = p.sigma_swing_acceleration * p.sigma_swing_acceleration;
    Eigen::Matrix2d Q;
    Q << q * dt * dt * dt / 3.0, q * dt * dt / 2.0, q * dt * dt / 2.0, q * dt;
    x_ = F * x_;
    P_ = F * P_ * F.transpose() + Q;
  }

  // The offset d of leg A from the centre in the odometry frame for a body heading `heading` (radians).
  core::Vec2 offset(double heading) const { return core::rotate({x_(0), half_width_}, heading); }

  // Fuses both legs seen at `leg1` and `leg2` (odometry frame) with the body at `heading`. Returns true
  // when leg1 was taken as leg A (false: leg2 is A). Never fails.
  bool update_pair(core::Vec2 leg1, core::Vec2 leg2, double heading, const GaitModelParams& p) {
    core::Vec2 d = (leg1 - leg2) * 0.5;
    const core::Vec2 predicted = offset(heading);
    const bool leg1_is_a = pairs_ == 0 || core::distance(d, predicted) <= core::distance(d, -predicted);
    if (!leg1_is_a) {
      d = -d;
    }
    const core::Vec2 body = core::rotate(d, -heading);
    if (pairs_ == 0) {
      x_(0) = body.x;
      half_width_ = std::clamp(body.y, -p.max_half_width, p.max_half_width);
    } else {
      const double S = P_(0, 0) + p.sigma_swing * p.sigma_swing;
      const Eigen::Vector2d K = P_.col(0) / S;
      x_ += K * (body.x - x_(0));
      const Eigen::Matrix2d I_KH = Eigen::Matrix2d::Identity() - K * Eigen::RowVector2d(1.0, 0.0);
      P_ = I_KH * P_ * I_KH.transpose() + K * (p.sigma_swing * p.sigma_swing) * K.transpose();
      half_width_ += p.width_smoothing * (body.y - half_width_);
      half_width_ = std::clamp(half_width_, -p.max_half_width, p.max_half_width);
    }
    ++pairs_;
    pair_heading_ = heading;
    return leg1_is_a;
  }

  // The body centre from one seen leg (odometry frame), taking it as whichever of A and B the prediction
  // `centre` puts nearer. Returns false (and leaves `out` alone) when the choice is not clear: the leg is
  // not at least `margin` (share of |d|) nearer one of them than the other.
  bool centre_from_leg(core::Vec2 leg, core::Vec2 centre, double heading, double margin,
                       core::Vec2& out) const {
    const core::Vec2 d = offset(heading);
    const double to_a = core::distance(leg, centre + d);
    const double to_b = core::distance(leg, centre - d);
    if (std::abs(to_a - to_b) <= margin * d.norm()) {
      return false;
    }
    out = to_a < to_b ? leg - d : leg + d;
    return true;
  }

  // True once enough pairs have been seen for the offsets to mean something.
  // Enough pairs seen, and the body has not turned by more than max_heading_change since the latest: the
  // half width and which leg is A were learnt in a body frame that a turn on the spot has mirrored.
  bool usable(const GaitModelParams& p, double heading) const {
    return pairs_ >= p.min_pairs &&
           std::abs(core::angle_difference(heading, pair_heading_)) <= p.max_heading_change;
  }
  double swing() const { return x_(0); }
  double swing_variance() const { return P_(0, 0); }
  double half_width() const { return half_width_; }

 private:
  static constexpr double kPi = 3.14159265358979323846;
  static constexpr double kOmegaScale = 5.0;  // rad/s: the swing rate's initial sigma = swing sigma * this

  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();  // swing (m), swing rate (m/s)
  Eigen::Matrix2d P_ = Eigen::Matrix2d::Identity();
  double half_width_ = 0.0;
  double pair_heading_ = 0.0;  // body heading at the latest pair
  int pairs_ = 0;
};

}  // namespace robogame::perception
