# Reading recordings, odometry and labels, and CLEAR MOT scoring, for robogame-tool and the tests.
# robogame_line_reader (plain or gzip text files) is also used by the rig's laser CSV scene.
add_library(robogame_line_reader STATIC line_reader.cpp)
target_link_libraries(robogame_line_reader PRIVATE ZLIB::ZLIB robogame_files robogame_warnings)

add_library(robogame_recordings STATIC recordings.cpp clear_mot.cpp)
target_link_libraries(robogame_recordings PUBLIC robogame_core robogame_perception robogame_line_reader
                      PRIVATE robogame_warnings)
