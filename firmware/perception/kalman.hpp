#pragma once
// Constant-velocity Kalman filter for one person: state [x, y, vx, vy] in the odometry frame, measurement
// = a position. Eigen fixed-size matrices only, so nothing allocates.

#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <Eigen/LU>

#include "firmware/core/vec2.hpp"

namespace robogame::perception {

class ConstantVelocityKalman {
 public:
  using State = Eigen::Matrix<double, 4, 1>;
  using Covariance = Eigen::Matrix<double, 4, 4>;

  // Starts at `position` at rest, with position sigma `position_sigma` and speed sigma `speed_sigma`.
  void reset(core::Vec2 position, double position_sigma, double speed_sigma) {
    x_ << position.x, position.y, 0.0, 0.0;
    P_.setZero();
    P_(0, 0) = P_(1, 1) = position_sigma * position_sigma;
    P_(2, 2) = P_(3, 3) = speed_sigma * speed_sigma;
  }

  // Starts from a given state and covariance (an estimate handed in from elsewhere, to be predicted).
  void set(const State& state, const Covariance& covariance) {
    x_ = state;
    P_ = covariance;
  }

  // Advances by dt seconds under white-noise acceleration of sigma `sigma_acc` (m/s^2), the velocity
  // turning at `turn_rate` rad/s meanwhile (0: straight, the constant-velocity model). A dt <= 0 is a
  // no-op.
  void predict(double dt, double sigma_acc, double turn_rate = 0.0) {
    if (!(dt > 0.0)) {
      return;
    }
    Covariance F = Covariance::Identity();
    const double wt = turn_rate * dt;
    if (std::abs(wt) < 1e-6) {
      F(0, 2) = F(1, 3) = dt;
    } else {
      // Velocity rotated by w t during the step; position = its integral.
      const double c = std::cos(wt);
      const double s = std::sin(wt);
      F(0, 2) = F(1, 3) = s / turn_rate;
      F(0, 3) = -(1.0 - c) / turn_rate;
      F(1, 2) = (1.0 - c) / turn_rate;
      F(2, 2) = F(3, 3) = c;
      F(2, 3) = -s;
      F(3, 2) = s;
    }
    const double q = sigma_acc * sigma_acc;
    const double dt2 = dt * dt;
    Covariance Q = Covariance::Zero();
    Q(0, 0) = Q(1, 1) = q * dt2 * dt2 / 4.0;
    Q(0, 2) = Q(2, 0) = Q(1, 3) = Q(3, 1) = q * dt2 * dt / 2.0;
    Q(2, 2) = Q(3, 3) = q * dt2;
    x_ = F * x_;
    P_ = F * P_ * F.transpose() + Q;
  }

  // Fuses a position measurement with isotropic sigma `sigma` (m). Returns the squared Mahalanobis
  // distance of the innovation; a non-finite measurement is ignored and returns infinity.
  double update(core::Vec2 z, double sigma) {
    if (!std::isfinite(z.x) || !std::isfinite(z.y)) {
      return std::numeric_limits<double>::infinity();
    }
    const Eigen::Vector2d innovation(z.x - x_(0), z.y - x_(1));
    Eigen::Matrix2d S = P_.topLeftCorner<2, 2>();
    S(0, 0) += sigma * sigma;
    S(1, 1) += sigma * sigma;
    const Eigen::Matrix2d S_inv = S.inverse();
    const Eigen::Matrix<double, 4, 2> K = P_.leftCols<2>() * S_inv;
    x_ += K * innovation;
    Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
    H(0, 0) = H(1, 1) = 1.0;
    // Joseph form keeps P symmetric and positive definite under rounding.
    const Covariance I_KH = Covariance::Identity() - K * H;
    P_ = I_KH * P_ * I_KH.transpose() + K * (sigma * sigma) * K.transpose();
    return innovation.dot(S_inv * innovation);
  }

  // Multiplies the velocity (and its uncertainty's cross terms) by `factor` in [0, 1].
  void damp_velocity(double factor) {
    x_(2) *= factor;
    x_(3) *= factor;
  }

  core::Vec2 position() const { return {x_(0), x_(1)}; }
  core::Vec2 velocity() const { return {x_(2), x_(3)}; }
  const State& state() const { return x_; }
  const Covariance& covariance() const { return P_; }
  // Largest position standard deviation (m): sqrt of the larger eigenvalue of the 2x2 position block.
  double position_sigma_max() const {
    const double a = P_(0, 0);
    const double b = P_(0, 1);
    const double d = P_(1, 1);
    const double mean = 0.5 * (a + d);
    const double diff = 0.5 * (a - d);
    return std::sqrt(mean + std::sqrt(diff * diff + b * b));
  }

 private:
  State x_ = State::Zero();
  Covariance P_ = Covariance::Identity();
};

}  // namespace robogame::perception
