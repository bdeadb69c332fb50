#pragma once
// The simulated person's body: it follows a desired velocity with a person's acceleration, faces where it
// is told (its walking direction, or the robot when stepping sideways) and does not walk through walls. The
// laser sees its two legs, swinging with the gait (app/robogame-sim/world/gait.hpp).

#include <array>

#include "app/robogame-sim/world/gait.hpp"
#include "app/robogame-sim/world/geometry.hpp"
#include "app/robogame-sim/world/scene.hpp"
#include "firmware/core/pose2.hpp"

namespace robogame::sim {

struct PersonBodyParams {
  GaitParams gait;             // the legs as the laser sees them
  double accel = 1.5;          // m/s^2
  double turn_rate = 4.0;      // rad/s
  double body_radius_m = 0.2;  // for collisions with the robot and the walls
};

// A person walking towards something they see (the robot) slows so that they can stop `gap_m` from its
// rim with `decel` (m/s^2): the part of `desired` towards the circle is cut to sqrt(2 decel (gap - gap_m)),
// zero at or inside gap_m. Motion away or across is kept. Returns the velocity; never fails.
core::Vec2 brake_for(core::Vec2 desired, const Circle& body, const Circle& obstacle, double gap_m,
                     double decel);

// A person walking by passes something in their way at a personal distance instead of walking up to it:
// when the straight line of `desired` would come within `clearance_m` of the rim of `obstacle` (within
// `look_ahead_m` of it), the walking direction turns to the nearer side of the circle of radius obstacle +
// body + clearance_m, at the same speed; already inside that circle, they walk along it or away. A desired
// velocity that leads away from it, or an obstacle beyond look_ahead_m, is kept. Returns the velocity;
// never fails.
core::Vec2 steer_around(core::Vec2 desired, const Circle& body, const Circle& obstacle, double clearance_m,
                        double look_ahead_m);

class PersonBody {
 public:
  PersonBody(const PersonBodyParams& params, const core::Pose2& start) : params_(params), pose_(start) {}

  // Moves for dt towards the desired world velocity, turning towards `facing` (radians, world frame). A step
  // into a wall or obstacle stops the body or slides it along; so does a step into `keep_out` when given
  // (the robot: a person who sees it does not walk their body into it, also not when sliding along a
  // chair). Returns nothing; never fails.
  void step(core::Vec2 desired_velocity, double facing, double dt, const Scene& scene,
            const Circle* keep_out = nullptr);

  // The two leg circles, world frame. Returns them.
  std::array<Circle, 2> legs() const;
  Circle disc() const { return {pose_.position, params_.body_radius_m}; }
  const core::Pose2& pose() const { return pose_; }
  core::Vec2 velocity() const { return velocity_; }
  double distance_walked() const { return walked_; }
  // The deceleration a person brakes with for something they see ahead: a little below their acceleration,
  // so that the body (which follows its desired velocity within that acceleration) keeps up.
  double braking_decel() const { return 0.8 * params_.accel; }
  void place(const core::Pose2& pose);

 private:
  PersonBodyParams params_;
  core::Pose2 pose_;
  core::Vec2 velocity_;
  double phase_ = 0.0;
  double walked_ = 0.0;
};

}  // namespace robogame::sim
