robogame_add_test(game_test SOURCES game_test.cpp LIBS robogame_game)
