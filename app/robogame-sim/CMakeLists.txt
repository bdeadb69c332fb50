# robogame-sim: the simulated world, the player models and the paper's experiments (docs/simulator.md,
# docs/experiments.md). Its libraries are subfolders (added here like every module folder).
robogame_add_subfolders()

add_executable(robogame-sim main.cpp)
target_link_libraries(robogame-sim PRIVATE robogame_sim_experiments robogame_sim_recorder robogame_sim_safety
                      robogame_warnings)
