robogame_add_test(config_game_test SOURCES config_game_test.cpp LIBS robogame_config)
target_compile_definitions(config_game_test PRIVATE ROBOGAME_SHIPPED_CONFIG="${PROJECT_SOURCE_DIR}/config/robogame.toml")
