# robogame-sim: the simulated world, the player models and the paper's experiments (docs/simulator.md,
# docs/experiments.md). Its libraries are subfolders (added here like every module folder).
robogame_add_subfolders()

# Every cmd_*.cpp is one subcommand that registers itself (experiments/options.hpp). An object library, so
# that no registration is dropped by the linker; the options test links it too.
file(GLOB sim_commands CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_library(robogame_sim_commands OBJECT ${sim_commands})
target_link_libraries(robogame_sim_commands PUBLIC robogame_sim_experiments robogame_sim_recorder robogame_sim_safety
                      PRIVATE robogame_warnings)

add_executable(robogame-sim main.cpp)
target_link_libraries(robogame-sim PRIVATE robogame_sim_commands robogame_sim_experiments robogame_sim_recorder
                      robogame_warnings)
