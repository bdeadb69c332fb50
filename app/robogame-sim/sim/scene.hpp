#pragma once
// Rooms for the simulator read from a small TOML scene file (config/scenes/*.toml): the walls, the
// obstacles at laser height, and where the robot and the person start (the Scene itself is in
// app/robogame-sim/world/scene.hpp). Metres and degrees in the file, radians in memory.

#include <string>
#include <string_view>
#include <vector>

#include "app/robogame-sim/world/scene.hpp"

namespace robogame::sim {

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
