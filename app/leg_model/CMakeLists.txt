# The leg classifier's file: reading, checking and writing it, and the shipped model built in.
set(leg_model_file ${PROJECT_SOURCE_DIR}/config/leg_model.txt)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${leg_model_file})
file(READ ${leg_model_file} ROBOGAME_LEG_MODEL_TEXT)
configure_file(builtin_leg_model.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_leg_model.cpp @ONLY)
add_library(robogame_leg_model STATIC leg_model_file.cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_leg_model.cpp)
target_link_libraries(robogame_leg_model PUBLIC robogame_perception PRIVATE robogame_files robogame_warnings)
