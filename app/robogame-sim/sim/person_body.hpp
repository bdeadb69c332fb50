#pragma once
// A walking person as the laser sees it at 0.35 m: two legs (circles of about 0.06 m radius) that swing
// along the walking direction with the gait, side by side when standing. The body follows a desired
// velocity with a person's acceleration, faces where it is told (its walking direction, or the robot when
// stepping sideways) and does not walk through walls.

#include <array>

#include "app/robogame-sim/sim/geometry.hpp"
#include "app/robogame-sim/sim/scene.hpp"
#include "firmware/core/pose2.hpp"

namespace robogame::sim {

struct PersonBodyParams {
  double leg_radius_m = 0.06;
  double hip_half_width_m = 0.10;  // each leg's centre from the body's centre line
  double swing_per_speed = 0.18;   // m of fore-aft swing amplitude per m/s of walking speed
  double max_swing_m = 0.22;
  double stride_m = 0.6;       // distance walked per half gait cycle (one step)
  double accel = 1.5;          // m/s^2
  double turn_rate = 4.0;      // rad/s
  double body_radius_m = 0.2;  // for collisions with the robot and the walls
};

class PersonBody {
 public:
  PersonBody(const PersonBodyParams& params, const core::Pose2& start) : params_(params), pose_(start) {}

  // Moves for dt towards the desired world velocity, turning towards `facing` (radians, world frame). A step
  // into a wall or obstacle stops the body. Returns nothing; never fails.
  void step(core::Vec2 desired_velocity, double facing, double dt, const Scene& scene);

  // The two leg circles, world frame. Returns them.
  std::array<Circle, 2> legs() const;
  Circle disc() const { return {pose_.position, params_.body_radius_m}; }
  const core::Pose2& pose() const { return pose_; }
  core::Vec2 velocity() const { return velocity_; }
  double distance_walked() const { return walked_; }
  void place(const core::Pose2& pose);

 private:
  PersonBodyParams params_;
  core::Pose2 pose_;
  core::Vec2 velocity_;
  double phase_ = 0.0;
  double walked_ = 0.0;
};

}  // namespace robogame::sim
