robogame_add_test(cli_test SOURCES cli_test.cpp LIBS robogame_cli)
