# The experiments of robogame-sim: sessions of the simulated world with the real controller, data files and
# the figure scripts' invocation (docs/experiments.md).
add_library(robogame_sim_experiments STATIC game_probe.cpp session.cpp output.cpp options.cpp experiments.cpp
            player_file.cpp)
target_link_libraries(robogame_sim_experiments PUBLIC robogame_sim robogame_controller robogame_cbr
                      robogame_game_store robogame_hal_clock robogame_leg_model robogame_json
                      PRIVATE robogame_cli robogame_config robogame_face_file robogame_warnings)
target_compile_definitions(robogame_sim_experiments PRIVATE ROBOGAME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET robogame_field)
  target_link_libraries(robogame_sim_experiments PRIVATE robogame_field)
  target_compile_definitions(robogame_sim_experiments PRIVATE ROBOGAME_SIM_HAVE_FIELD=1)
endif()
