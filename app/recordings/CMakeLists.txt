# Reading recordings, odometry and labels, and CLEAR MOT scoring, for robogame-tool and the tests.
add_library(robogame_recordings STATIC recordings.cpp clear_mot.cpp)
target_link_libraries(robogame_recordings PUBLIC robogame_core robogame_perception PRIVATE robogame_warnings)
