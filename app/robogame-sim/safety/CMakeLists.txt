# robogame-sim safety: the safety sweep over scenes, players and bystanders (docs/simulator.md). The
# lounge and the corridor are built in from config/scenes/*.toml, so the files are the scenes.
set(ROBOGAME_SAFETY_SCENES lounge corridor)
set(scene_texts "")
foreach(name IN LISTS ROBOGAME_SAFETY_SCENES)
  set(file "${PROJECT_SOURCE_DIR}/config/scenes/${name}.toml")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${file}")
  file(READ "${file}" text)
  string(APPEND scene_texts "inline constexpr std::string_view k_${name}_toml = R\"robogame_scene(${text})robogame_scene\";\n")
endforeach()
file(CONFIGURE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_scenes.hpp"
     CONTENT "#pragma once\n// Generated from config/scenes/*.toml by app/robogame-sim/safety/CMakeLists.txt.\n#include <string_view>\nnamespace robogame::sim::generated {\n${scene_texts}}\n")

add_library(robogame_sim_safety STATIC scenes.cpp safety_sweep.cpp)
target_include_directories(robogame_sim_safety PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(robogame_sim_safety PUBLIC robogame_sim_experiments robogame_sim PRIVATE robogame_warnings)
