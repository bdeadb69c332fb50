# The robot's face: game situation -> named expression -> animated 16 x 8 frame (docs/head.md).
add_library(robogame_face STATIC face.cpp)
target_link_libraries(robogame_face PUBLIC robogame_core robogame_game PRIVATE robogame_warnings)
