#pragma once

#include "firmware/core/angles.hpp"
#include "firmware/core/vec2.hpp"

namespace robogame::core {

// A rigid 2D pose: position and heading (radians, counter-clockwise). As a transform it maps points given in
// the pose's own frame into the parent frame.
struct Pose2 {
  Vec2 position;
  double heading = 0.0;

  constexpr Pose2() = default;
  constexpr Pose2(Vec2 p, double h) : position(p), heading(h) {}
  constexpr Pose2(double x, double y, double h) : position(x, y), heading(h) {}

  // Local point -> parent frame.
  Vec2 transform(Vec2 local) const { return position + rotate(local, heading); }
  // Parent-frame point -> local frame.
  Vec2 inverse_transform(Vec2 parent) const { return rotate(parent - position, -heading); }
  // Composition: (*this) then (local), i.e. local is expressed in this pose's frame.
  Pose2 compose(const Pose2& local) const {
    return {transform(local.position), wrap_angle(heading + local.heading)};
  }
  // The pose of the parent frame seen from this pose's frame.
  Pose2 inverse() const { return {rotate(-position, -heading), wrap_angle(-heading)}; }
  // other expressed in this pose's frame: inverse() composed with other.
  Pose2 relative(const Pose2& other) const {
    return {inverse_transform(other.position), angle_difference(other.heading, heading)};
  }
};

// Body velocity of a holonomic base: vx forward, vy left (m/s), omega counter-clockwise (rad/s).
struct Twist2 {
  double vx = 0.0;
  double vy = 0.0;
  double omega = 0.0;

  friend constexpr bool operator==(const Twist2&, const Twist2&) = default;
  Vec2 linear() const { return {vx, vy}; }
};

}  // namespace robogame::core
