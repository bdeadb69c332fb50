robogame_add_test(recordings_test SOURCES tables_test.cpp line_reader_test.cpp
                  LIBS robogame_recordings ZLIB::ZLIB)
