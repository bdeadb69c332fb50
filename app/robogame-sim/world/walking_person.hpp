#pragma once
// A walking person seen by a laser at knee height: two legs (circles of about 0.06 m radius) that swing
// with the gait around the body centre. The gait phase advances with the distance walked, so a standing
// person has both legs side by side, and a walking one alternates a stance leg and a swinging leg.

#include "app/robogame-sim/world/ray_caster.hpp"
#include "firmware/core/vec2.hpp"

namespace robogame::sim {

struct GaitParams {
  double leg_radius = 0.06;       // m
  double hip_half_width = 0.10;   // m, each leg's offset from the centre across the walking direction
  double stride_length = 1.2;     // m per full gait cycle (two steps)
  double swing_amplitude = 0.22;  // m, forward-backward leg excursion at full walking speed
  double full_swing_speed = 0.8;  // m/s at and above which the swing has its full amplitude
};

class WalkingPerson {
 public:
  explicit WalkingPerson(const GaitParams& gait = {}) : gait_(gait) {}

  // Moves the body centre to `position` facing `heading` (radians), walking at `speed` m/s; the gait
  // phase advances by the distance from the previous position.
  void set_state(core::Vec2 position, double heading, double speed);

  core::Vec2 position() const { return position_; }
  double heading() const { return heading_; }
  // Centres of the left and right leg (world frame).
  core::Vec2 left_leg() const;
  core::Vec2 right_leg() const;
  // Adds the two legs to the scene.
  void add_to(Scene& scene) const;

 private:
  core::Vec2 leg(double side, double phase_offset) const;

  GaitParams gait_;
  core::Vec2 position_;
  double heading_ = 0.0;
  double speed_ = 0.0;
  double phase_ = 0.0;  // radians
  bool placed_ = false;
};

}  // namespace robogame::sim
