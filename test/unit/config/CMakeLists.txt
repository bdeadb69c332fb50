robogame_add_test(config_test SOURCES config_test.cpp LIBS robogame_config)
target_compile_definitions(config_test PRIVATE ROBOGAME_SHIPPED_CONFIG="${PROJECT_SOURCE_DIR}/config/robogame.toml")

# The command line contract of `robogame --check-config`: exit 0 on the shipped file, 2 naming every error.
add_test(NAME check_config_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_config_cli.sh $<TARGET_FILE:robogame>
                 ${PROJECT_SOURCE_DIR}/config/robogame.toml)
set_tests_properties(check_config_cli PROPERTIES LABELS "unit;host")
