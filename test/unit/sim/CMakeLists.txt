robogame_add_test(sim_world_test SOURCES world_test.cpp LIBS robogame_sim robogame_perception)
if(TARGET sim_world_test)
  target_compile_definitions(sim_world_test PRIVATE ROBOGAME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
robogame_add_test(sim_options_test SOURCES options_test.cpp LIBS robogame_sim_experiments robogame_sim_commands)
robogame_add_test(sim_experiments_test SOURCES experiments_test.cpp LIBS robogame_sim_experiments)
robogame_add_test(sim_session_test SOURCES session_test.cpp waiting_player_test.cpp LIBS robogame_sim_experiments)
robogame_add_test(sim_recorder_test SOURCES recorder_test.cpp
                  LIBS robogame_sim_recorder robogame_recordings robogame_perception robogame_leg_model)
