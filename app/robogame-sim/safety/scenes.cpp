#include "app/robogame-sim/safety/scenes.hpp"

#include "app/robogame-sim/sim/scene.hpp"
#include "builtin_scenes.hpp"

namespace robogame::sim {

std::optional<Scene> builtin_scene(std::string_view name) {
  if (name == "lab") {
    return default_scene();
  }
  std::string_view text;
  if (name == "lounge") {
    text = generated::k_lounge_toml;
  } else if (name == "corridor") {
    text = generated::k_corridor_toml;
  } else {
    return std::nullopt;
  }
  const SceneLoadResult r = parse_scene(text, name);
  // The files are checked by SafetyScenes.BuiltInScenesAreTheFilesAndValid; a broken one is no scene.
  if (!r.ok()) {
    return std::nullopt;
  }
  return r.scene;
}

std::vector<Scene> safety_scenes() {
  std::vector<Scene> scenes;
  for (const std::string_view name : {"lab", "lounge", "corridor"}) {
    if (std::optional<Scene> s = builtin_scene(name)) {
      scenes.push_back(*s);
    }
  }
  return scenes;
}

}  // namespace robogame::sim
