# Leg detection and person tracking from the laser (docs/perception.md).
add_library(robogame_perception STATIC leg_detector.cpp leg_features.cpp leg_model.cpp tracker.cpp
  scan_matcher.cpp)
target_link_libraries(robogame_perception PUBLIC robogame_core PRIVATE robogame_warnings)
