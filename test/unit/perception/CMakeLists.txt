robogame_add_test(perception_test
  SOURCES leg_detector_test.cpp recent_path_test.cpp tracker_sim_test.cpp recordings_test.cpp
          prediction_test.cpp scan_matcher_test.cpp
  LIBS robogame_perception robogame_leg_model robogame_sim_world robogame_recordings robogame_alloc_counter)
# The real recordings are part of the repository (test/data/laser/README.md).
if(TARGET perception_test)
  target_compile_definitions(perception_test PRIVATE
    ROBOGAME_LASER_DATA_DIR="${PROJECT_SOURCE_DIR}/test/data/laser")
endif()
