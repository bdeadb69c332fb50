#pragma once
// A room of the simulated world: its walls and the obstacles at laser height, and where the robot and the
// person start. Everything in the world frame, metres and radians. The TOML scene files are read by
// app/robogame-sim/sim/scene.hpp; tests and the rig may also build a Scene directly.

#include <string>
#include <vector>

#include "app/robogame-sim/world/geometry.hpp"
#include "firmware/core/pose2.hpp"

namespace robogame::sim {

struct Scene {
  std::string name = "empty";
  double width_m = 6.0;  // a loaded room is the rectangle (0, 0) - (width, depth), walls on its four sides
  double depth_m = 5.0;
  std::vector<Segment> segments;  // the four walls first, then extra walls and box sides
  std::vector<Circle> circles;    // pillars, table and chair legs
  core::Pose2 robot_start{1.5, 2.5, 0.0};
  core::Pose2 person_start{4.5, 2.5, 3.14159265358979323846};

  // Whether a disc of radius r at p overlaps a wall or an obstacle. Returns true on overlap.
  bool collides(core::Vec2 p, double r) const;
  // Distance from p to the nearest wall or obstacle surface (negative inside a circle). Returns it, or a
  // large number in an empty scene.
  double clearance(core::Vec2 p) const;
  // Whether p lies inside the room's rectangle with a margin. Returns true inside.
  bool inside(core::Vec2 p, double margin) const;
  // Removes every segment and circle. Never fails.
  void clear() {
    segments.clear();
    circles.clear();
  }
};

}  // namespace robogame::sim
