#include "app/robogame-sim/sim/person_body.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/core/angles.hpp"

namespace robogame::sim {

core::Vec2 brake_for(core::Vec2 desired, const Circle& body, const Circle& obstacle, double gap_m,
                     double decel) {
  const core::Vec2 to = obstacle.centre - body.centre;
  const double n = to.norm();
  if (n <= 1e-9) {
    return desired;
  }
  const core::Vec2 u = to / n;
  const double towards = desired.dot(u);
  const double room = n - obstacle.radius - body.radius - gap_m;
  const double cap = room > 0.0 ? std::sqrt(2.0 * std::max(decel, 0.0) * room) : 0.0;
  if (towards > cap) {
    desired -= u * (towards - cap);
  }
  return desired;
}

core::Vec2 steer_around(core::Vec2 desired, const Circle& body, const Circle& obstacle, double clearance_m,
                        double look_ahead_m) {
  const double speed = desired.norm();
  const core::Vec2 to = obstacle.centre - body.centre;
  const double n = to.norm();
  if (speed <= 1e-9 || n <= 1e-9 || n - obstacle.radius - body.radius > look_ahead_m) {
    return desired;
  }
  const double keep = obstacle.radius + body.radius + clearance_m;
  // The half-angle of the cone the circle of `keep` fills as seen from the person (a right angle once
  // inside it: never towards its centre).
  const double half = n > keep ? std::asin(keep / n) : core::kPi / 2;
  const double off = core::angle_difference(desired.angle(), to.angle());
  if (std::abs(off) >= half) {
    return desired;
  }
  const double side = off >= 0.0 ? 1.0 : -1.0;
  return core::unit_vector(to.angle() + side * half) * speed;
}

void PersonBody::place(const core::Pose2& pose) {
  pose_ = pose;
  velocity_ = {};
}

void PersonBody::step(core::Vec2 desired_velocity, double facing, double dt, const Scene& scene,
                      const Circle* keep_out) {
  if (dt <= 0.0) {
    return;
  }
  if (!std::isfinite(desired_velocity.x) || !std::isfinite(desired_velocity.y)) {
    desired_velocity = {};
  }
  const core::Vec2 dv = desired_velocity - velocity_;
  const double max_dv = params_.accel * dt;
  const double n = dv.norm();
  velocity_ += n > max_dv ? dv * (max_dv / n) : dv;
  // Blocked: a wall or obstacle, or the keep-out circle overlapped and come nearer to.
  const auto blocked = [&](core::Vec2 p) {
    if (scene.collides(p, params_.body_radius_m)) {
      return true;
    }
    if (keep_out == nullptr) {
      return false;
    }
    const double d = core::distance(p, keep_out->centre);
    return d < keep_out->radius + params_.body_radius_m &&
           d < core::distance(pose_.position, keep_out->centre);
  };
  core::Vec2 next = pose_.position + velocity_ * dt;
  if (blocked(next)) {
    // Blocked: step around the obstacle in the nearest free direction (people slide along furniture).
    bool found = false;
    for (const double turn : {0.4, -0.4, 0.8, -0.8, 1.2, -1.2, 1.6, -1.6}) {
      const core::Vec2 v = core::rotate(velocity_, turn);
      if (!blocked(pose_.position + v * dt)) {
        velocity_ = v;
        next = pose_.position + v * dt;
        found = true;
        break;
      }
    }
    if (!found) {
      velocity_ = {};
      next = pose_.position;
    }
  }
  walked_ += core::distance(next, pose_.position);
  pose_.position = next;
  if (std::isfinite(facing)) {
    const double turn = core::angle_difference(facing, pose_.heading);
    const double max_turn = params_.turn_rate * dt;
    pose_.heading = core::wrap_angle(pose_.heading + std::clamp(turn, -max_turn, max_turn));
  }
  const double speed = velocity_.norm();
  phase_ = advance_gait_phase(params_.gait, phase_, speed * dt);
}

std::array<Circle, 2> PersonBody::legs() const {
  return leg_circles(params_.gait, pose_, velocity_.norm(), phase_);
}

}  // namespace robogame::sim
