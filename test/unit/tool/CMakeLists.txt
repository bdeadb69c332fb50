# The command line of robogame-tool: --help of every command and subcommand, one-line usage errors, and
# the refusals of track, score-tracks and follow-nearest on input that cannot be scored.
add_test(NAME tool_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tool_cli.sh $<TARGET_FILE:robogame-tool>)
set_tests_properties(tool_cli PROPERTIES LABELS "unit;host")
