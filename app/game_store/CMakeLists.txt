# The game's persistence glue shared by the service and the simulator: controller events -> hal/store.
add_library(robogame_game_store STATIC game_recorder.cpp)
target_link_libraries(robogame_game_store PUBLIC robogame_controller robogame_store spdlog::spdlog
                      PRIVATE robogame_warnings)
