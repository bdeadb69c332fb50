robogame_add_test(face_test SOURCES face_test.cpp face_file_test.cpp
                  LIBS robogame_face robogame_face_file robogame_alloc_counter)
target_compile_definitions(face_test PRIVATE ROBOGAME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The command line contract of `robogame-tool face`.
add_test(NAME face_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/face_cli.sh $<TARGET_FILE:robogame-tool>
                               ${PROJECT_SOURCE_DIR}/config/face.txt)
set_tests_properties(face_cli PROPERTIES LABELS "unit;host")
