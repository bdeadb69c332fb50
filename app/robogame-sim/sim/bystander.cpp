#include "app/robogame-sim/sim/bystander.hpp"

#include "firmware/core/angles.hpp"

#include <cmath>

namespace robogame::sim {

core::Vec2 random_clear_spot(const Scene& scene, double clear_m, Rng& rng) {
  for (int i = 0; i < 200; ++i) {
    const core::Vec2 p{rng.uniform(clear_m, scene.width_m - clear_m),
                       rng.uniform(clear_m, scene.depth_m - clear_m)};
    if (!scene.collides(p, clear_m)) {
      return p;
    }
  }
  return {scene.width_m / 2, scene.depth_m / 2};
}

Bystander::Bystander(const BystanderParams& params, const PersonBodyParams& body, const Scene& scene,
                     std::uint64_t seed)
    : params_(params), rng_(seed), body_(body, core::Pose2{}) {
  // Not on top of the robot or the player at the start.
  core::Vec2 start = random_clear_spot(scene, params_.wall_clear_m, rng_);
  for (int i = 0; i < 50 && (core::distance(start, scene.robot_start.position) < params_.start_clear_m ||
                             core::distance(start, scene.person_start.position) < params_.start_clear_m);
       ++i) {
    start = random_clear_spot(scene, params_.wall_clear_m, rng_);
  }
  body_.place({start, rng_.uniform(-core::kPi, core::kPi)});
  pick_spot(scene);
}

void Bystander::pick_spot(const Scene& scene) {
  spot_ = random_clear_spot(scene, params_.wall_clear_m, rng_);
  speed_ = rng_.uniform(params_.min_speed, params_.max_speed);
  held_up_for_s_ = 0.0;
}

void Bystander::step(double dt, const Scene& scene, const Circle& robot, std::span<const Circle> others) {
  const core::Pose2& pose = body_.pose();
  core::Vec2 v;
  double facing = pose.heading;
  if (pause_left_s_ > 0.0) {
    pause_left_s_ -= dt;
    if (pause_left_s_ <= 0.0) {
      pick_spot(scene);
    }
  } else {
    // A spot where the robot now stands (within the personal distance of its rim) is not walked to.
    if (core::distance(spot_, robot.centre) < robot.radius + body_.disc().radius + params_.personal_gap_m) {
      pick_spot(scene);
    }
    const core::Vec2 to_spot = spot_ - pose.position;
    const double d = to_spot.norm();
    if (d <= params_.arrive_m) {
      pause_left_s_ = rng_.uniform(0.0, params_.max_pause_s) + dt;
    } else {
      v = to_spot * (speed_ / d);
      facing = to_spot.angle();
    }
  }
  // Nobody walks into another person: the part of the step towards one they touch is dropped.
  auto keep_off = [&](const Circle& c) {
    const core::Vec2 to = c.centre - pose.position;
    const double n = to.norm();
    if (c.radius > 0.0 && n > 1e-9 && n - c.radius - body_.disc().radius < 0.02) {
      const core::Vec2 u = to / n;
      const double towards = v.dot(u);
      if (towards > 0.0) {
        v -= u * towards;
      }
    }
  };
  // The robot they see in their way: they walk round it at a personal distance; one that moves into their
  // way anyway they brake for in time and stop robot_gap_m from its rim.
  v = steer_around(v, body_.disc(), robot, params_.personal_gap_m, params_.look_ahead_m);
  v = brake_for(v, body_.disc(), robot, params_.robot_gap_m, body_.braking_decel());
  for (const Circle& c : others) {
    keep_off(c);
  }
  body_.step(v, facing, dt, scene, &robot);
  if (pause_left_s_ <= 0.0 && body_.velocity().norm() < 0.1 * speed_) {
    held_up_for_s_ += dt;
    if (held_up_for_s_ >= params_.held_up_s) {
      pick_spot(scene);
    }
  } else {
    held_up_for_s_ = 0.0;
  }
}

}  // namespace robogame::sim
