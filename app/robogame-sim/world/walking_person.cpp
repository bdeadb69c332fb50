#include "app/robogame-sim/world/walking_person.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/core/angles.hpp"

namespace robogame::sim {

void WalkingPerson::set_state(core::Vec2 position, double heading, double speed) {
  if (placed_) {
    phase_ += core::kTwoPi * core::distance(position, position_) / gait_.stride_length;
    phase_ = std::fmod(phase_, core::kTwoPi);
  }
  placed_ = true;
  position_ = position;
  heading_ = heading;
  speed_ = speed;
}

core::Vec2 WalkingPerson::leg(double side, double phase_offset) const {
  const double amplitude = gait_.swing_amplitude * std::clamp(speed_ / gait_.full_swing_speed, 0.0, 1.0);
  const double forward = amplitude * std::sin(phase_ + phase_offset);
  const core::Vec2 local{forward, side * gait_.hip_half_width};
  return position_ + core::rotate(local, heading_);
}

core::Vec2 WalkingPerson::left_leg() const {
  return leg(+1.0, 0.0);
}

core::Vec2 WalkingPerson::right_leg() const {
  return leg(-1.0, core::kPi);
}

void WalkingPerson::add_to(Scene& scene) const {
  scene.circles.push_back({left_leg(), gait_.leg_radius});
  scene.circles.push_back({right_leg(), gait_.leg_radius});
}

}  // namespace robogame::sim
