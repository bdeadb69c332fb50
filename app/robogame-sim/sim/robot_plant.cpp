#include "app/robogame-sim/sim/robot_plant.hpp"

#include <algorithm>
#include <cmath>

namespace robogame::sim {
namespace {

double approach(double current, double target, double max_step) {
  return current + std::clamp(target - current, -max_step, max_step);
}

// Pose after moving with a body twist for dt (heading at mid-step).
core::Pose2 integrate(const core::Pose2& p, const core::Twist2& t, double dt) {
  const double mid = p.heading + 0.5 * t.omega * dt;
  const core::Vec2 v = core::rotate(t.linear(), mid);
  return {p.position + v * dt, core::wrap_angle(p.heading + t.omega * dt)};
}

}  // namespace

RobotPlant::RobotPlant(const RobotPlantParams& params, const core::Pose2& start, std::uint64_t seed)
    : params_(params), rng_(seed), pose_(start), odometry_(0.0, 0.0, 0.0) {
  scale_ = 1.0 + rng_.uniform(-params_.odom_scale_error, params_.odom_scale_error);
}

void RobotPlant::place(const core::Pose2& pose) {
  pose_ = pose;
  twist_ = {};
}

bool RobotPlant::step(const core::Twist2& command, double dt, const Scene& scene, const Circle& person_disc) {
  if (dt <= 0.0) {
    return true;
  }
  core::Twist2 target = command;
  if (!std::isfinite(target.vx) || !std::isfinite(target.vy) || !std::isfinite(target.omega)) {
    target = {};
  }
  const double speed = std::hypot(target.vx, target.vy);
  if (speed > params_.max_linear_speed) {
    target.vx *= params_.max_linear_speed / speed;
    target.vy *= params_.max_linear_speed / speed;
  }
  target.omega = std::clamp(target.omega, -params_.max_angular_speed, params_.max_angular_speed);
  // The linear ramp acts on the velocity vector, as the three wheels' ramps do together.
  const core::Vec2 dv = target.linear() - twist_.linear();
  const double dv_norm = dv.norm();
  const double max_dv = params_.linear_accel * dt;
  const core::Vec2 step_v = dv_norm > max_dv ? dv * (max_dv / dv_norm) : dv;
  twist_.vx += step_v.x;
  twist_.vy += step_v.y;
  twist_.omega = approach(twist_.omega, target.omega, params_.angular_accel * dt);

  // A move is refused when it would overlap a wall, an obstacle or the person and bring the robot nearer
  // to it than it is: a robot that touches something can still back off (it would otherwise be held for
  // ever, each small first step of its acceleration ramp still overlapping).
  const double clearance_now = scene.clearance(pose_.position);
  const core::Pose2 next = integrate(pose_, twist_, dt);
  const double clearance_next = scene.clearance(next.position);
  const double to_person = core::distance(next.position, person_disc.centre);
  const bool hits_person = person_disc.radius > 0.0 && to_person < params_.radius_m + person_disc.radius &&
                           to_person < core::distance(pose_.position, person_disc.centre);
  bool free = true;
  if ((clearance_next < params_.radius_m && clearance_next < clearance_now) || hits_person) {
    ++counters_.bumps;
    twist_.vx = 0.0;
    twist_.vy = 0.0;
    pose_.heading = next.heading;
    free = false;
  } else {
    pose_ = next;
  }
  // The wheels report the velocity they turned at (zero when blocked), with noise and a scale error.
  measured_.vx = twist_.vx * scale_ * (1.0 + rng_.normal(params_.odom_linear_sigma));
  measured_.vy = twist_.vy * scale_ * (1.0 + rng_.normal(params_.odom_linear_sigma));
  measured_.omega = twist_.omega * (1.0 + rng_.normal(params_.odom_angular_sigma));
  odometry_ = integrate(odometry_, measured_, dt);
  return free;
}

}  // namespace robogame::sim
