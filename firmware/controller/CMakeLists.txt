add_library(robogame_controller STATIC controller.cpp)
target_link_libraries(robogame_controller PUBLIC robogame_core robogame_cbr robogame_field robogame_motion robogame_game robogame_face
                      robogame_perception PRIVATE robogame_warnings)
