add_library(robogame_game STATIC game.cpp)
target_link_libraries(robogame_game PUBLIC robogame_cbr robogame_field robogame_motion robogame_core
                      PRIVATE robogame_warnings)
