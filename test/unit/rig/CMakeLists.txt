robogame_add_test(rig_test SOURCES rig_config_test.cpp rig_command_test.cpp envelope_monitor_test.cpp
                  LIBS robogame_rig)
target_compile_definitions(rig_test PRIVATE ROBOGAME_SHIPPED_RIG_CONFIG="${PROJECT_SOURCE_DIR}/config/rig.toml")

# The command line contract: --help exits 0, a bad configuration exits 2 naming every problem.
add_test(NAME rig_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/rig_cli.sh $<TARGET_FILE:robogame-rig>)
set_tests_properties(rig_cli PROPERTIES LABELS host)
