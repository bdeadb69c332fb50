robogame_add_test(sim_world_test SOURCES world_test.cpp LIBS robogame_sim robogame_perception)
if(TARGET sim_world_test)
  target_compile_definitions(sim_world_test PRIVATE ROBOGAME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
