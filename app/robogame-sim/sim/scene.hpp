#pragma once
// A room for the simulator, read from a small TOML scene file (config/scenes/*.toml): the walls, the
// obstacles at laser height, and where the robot and the person start. Everything in the world frame,
// metres and degrees in the file, radians in memory.

#include <string>
#include <string_view>
#include <vector>

#include "app/robogame-sim/sim/geometry.hpp"
#include "firmware/core/pose2.hpp"

namespace robogame::sim {

struct Scene {
  std::string name = "empty";
  double width_m = 6.0;  // the room is the rectangle (0, 0) - (width, depth), walls on its four sides
  double depth_m = 5.0;
  std::vector<Segment> segments;  // the four walls first, then extra walls and box sides
  std::vector<Circle> circles;    // pillars, table and chair legs
  core::Pose2 robot_start{1.5, 2.5, 0.0};
  core::Pose2 person_start{4.5, 2.5, 3.14159265358979323846};

  // Whether a disc of radius r at p overlaps a wall or an obstacle. Returns true on overlap.
  bool collides(core::Vec2 p, double r) const;
  // Whether p lies inside the room's rectangle with a margin. Returns true inside.
  bool inside(core::Vec2 p, double margin) const;
};

struct SceneLoadResult {
  Scene scene;
  std::vector<std::string> errors;  // "SOURCE:LINE: key: problem", empty when the scene is valid
  bool ok() const { return errors.empty(); }
};

// Parses a scene from TOML text. Returns the scene and every problem found (syntax, wrong types, values out
// of range, unknown keys, starts inside an obstacle). Never throws.
SceneLoadResult parse_scene(std::string_view toml_text, std::string_view source_name);
// Reads and parses a scene file; an unreadable file is one error. Never throws.
SceneLoadResult load_scene_file(const std::string& path);

// The built-in default room (the same as config/scenes/lab.toml), for tests and when no file is given.
// Returns it; never fails.
Scene default_scene();

}  // namespace robogame::sim
