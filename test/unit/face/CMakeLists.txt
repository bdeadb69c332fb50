robogame_add_test(face_test SOURCES face_test.cpp face_file_test.cpp
                  LIBS robogame_face robogame_face_file robogame_alloc_counter)
target_compile_definitions(face_test PRIVATE ROBOGAME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
