#pragma once
// A walking person as a laser at knee height sees them: two legs (circles of about 0.06 m radius) that swing
// fore and aft with the gait around the body centre, side by side when standing. The gait phase advances
// with the distance walked (one step per stride_m), the swing grows with the walking speed. The simulator's
// person (app/robogame-sim/sim/person_body.hpp) and the perception tests' walkers both use this one model.

#include <array>

#include "app/robogame-sim/world/geometry.hpp"
#include "app/robogame-sim/world/scene.hpp"
#include "firmware/core/pose2.hpp"
#include "firmware/core/vec2.hpp"

namespace robogame::sim {

struct GaitParams {
  double leg_radius_m = 0.06;
  double hip_half_width_m = 0.10;  // each leg's centre from the body's centre line
  double swing_per_speed = 0.18;   // m of fore-aft swing amplitude per m/s of walking speed
  double max_swing_m = 0.22;
  double stride_m = 0.6;  // distance walked per half gait cycle (one step)
};

// The gait phase after walking `distance` metres from `phase` (radians, wrapped to [0, 2 pi)). Returns it.
double advance_gait_phase(const GaitParams& gait, double phase, double distance);

// The two leg circles (left, right; world frame) of a body at `body` walking at `speed` m/s at gait `phase`.
// Returns them; never fails.
std::array<Circle, 2> leg_circles(const GaitParams& gait, const core::Pose2& body, double speed,
                                  double phase);

// A person placed by the caller at each step (tests, benchmarks): no dynamics, no collisions.
class WalkingPerson {
 public:
  explicit WalkingPerson(const GaitParams& gait = {}) : gait_(gait) {}

  // Moves the body centre to `position` facing `heading` (radians), walking at `speed` m/s; the gait phase
  // advances by the distance from the previous position. Never fails.
  void set_state(core::Vec2 position, double heading, double speed);
  // Moves the body centre as set_state does but sets the gait phase instead of advancing it: a person
  // standing (speed 0: the legs side by side) or stepping on the spot (the legs swing as at `speed` while
  // the body stays). Never fails.
  void set_stance(core::Vec2 position, double heading, double speed, double phase);

  core::Vec2 position() const { return pose_.position; }
  double heading() const { return pose_.heading; }
  // The two leg circles, world frame. Returns them.
  std::array<Circle, 2> legs() const { return leg_circles(gait_, pose_, speed_, phase_); }
  core::Vec2 left_leg() const { return legs()[0].centre; }
  core::Vec2 right_leg() const { return legs()[1].centre; }
  // Adds the two legs to the scene's circles. Never fails.
  void add_to(Scene& scene) const;

 private:
  GaitParams gait_;
  core::Pose2 pose_;
  double speed_ = 0.0;
  double phase_ = 0.0;  // radians
  bool placed_ = false;
};

}  // namespace robogame::sim
