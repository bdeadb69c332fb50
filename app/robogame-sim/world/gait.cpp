#include "app/robogame-sim/world/gait.hpp"

#include <algorithm>
#include <cmath>

namespace robogame::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

double advance_gait_phase(const GaitParams& gait, double phase, double distance) {
  return std::fmod(phase + distance / gait.stride_m * kPi, 2.0 * kPi);
}

std::array<Circle, 2> leg_circles(const GaitParams& gait, const core::Pose2& body, double speed,
                                  double phase) {
  const double swing = std::min(gait.max_swing_m, gait.swing_per_speed * speed) * std::sin(phase);
  const core::Vec2 left = body.transform({swing, gait.hip_half_width_m});
  const core::Vec2 right = body.transform({-swing, -gait.hip_half_width_m});
  return {Circle{left, gait.leg_radius_m}, Circle{right, gait.leg_radius_m}};
}

void WalkingPerson::set_state(core::Vec2 position, double heading, double speed) {
  if (placed_) {
    phase_ = advance_gait_phase(gait_, phase_, core::distance(position, pose_.position));
  }
  placed_ = true;
  pose_ = {position, heading};
  speed_ = speed;
}

void WalkingPerson::set_stance(core::Vec2 position, double heading, double speed, double phase) {
  placed_ = true;
  pose_ = {position, heading};
  speed_ = speed;
  phase_ = phase;
}

void WalkingPerson::add_to(Scene& scene) const {
  for (const Circle& leg : legs()) {
    scene.circles.push_back(leg);
  }
}

}  // namespace robogame::sim
