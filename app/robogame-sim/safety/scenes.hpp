#pragma once
// The rooms of the safety sweep: the lab (config/scenes/lab.toml), a care-home lounge with a sofa,
// armchairs, tables and chairs (lounge.toml) and a corridor (corridor.toml). The lounge and the corridor
// are the files themselves, compiled in at build time.

#include <optional>
#include <string_view>
#include <vector>

#include "app/robogame-sim/world/scene.hpp"

namespace robogame::sim {

// The built-in scene of that name (lab, lounge, corridor), or nullopt for any other name. Never fails.
std::optional<Scene> builtin_scene(std::string_view name);
// lab, lounge and corridor, in that order. Returns them.
std::vector<Scene> safety_scenes();

}  // namespace robogame::sim
