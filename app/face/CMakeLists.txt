# The face file (config/face.txt): parsed and checked into firmware/face's fixed table. The shipped file is
# also compiled in, so the simulator, the tools and the service without a [head] frames path use it.
set(face_text_file ${PROJECT_SOURCE_DIR}/config/face.txt)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${face_text_file})
# As bytes: a string literal this long is beyond what -Wpedantic allows.
file(READ ${face_text_file} face_hex HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," ROBOGAME_FACE_BYTES "${face_hex}")
configure_file(builtin_face.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_face.cpp @ONLY)
add_library(robogame_face_file STATIC face_file.cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_face.cpp)
target_link_libraries(robogame_face_file PUBLIC robogame_face PRIVATE robogame_files robogame_warnings)
