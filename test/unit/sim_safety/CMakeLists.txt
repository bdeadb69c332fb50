robogame_add_test(sim_safety_test SOURCES two_people_test.cpp safety_sweep_test.cpp people_test.cpp LIBS robogame_sim_safety)
if(TARGET sim_safety_test)
  target_compile_definitions(sim_safety_test PRIVATE ROBOGAME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
