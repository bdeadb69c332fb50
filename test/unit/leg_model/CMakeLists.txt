robogame_add_test(leg_model_test
  SOURCES leg_features_test.cpp leg_model_file_test.cpp boosting_test.cpp
  LIBS robogame_leg_model robogame_leg_training robogame_perception)
target_compile_definitions(leg_model_test PRIVATE ROBOGAME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
