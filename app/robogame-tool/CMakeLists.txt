# Offline tools. Every cmd_*.cpp in this folder is one subcommand that registers itself (see command.hpp).
file(GLOB tool_commands CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(robogame-tool main.cpp control_client.cpp ${tool_commands})
target_compile_definitions(robogame-tool PRIVATE ROBOGAME_VERSION="${PROJECT_VERSION}")
target_link_libraries(robogame-tool PRIVATE robogame_cli robogame_warnings)
# Libraries that commands need are linked here, one line each.
target_link_libraries(robogame-tool PRIVATE robogame_recordings robogame_perception robogame_config)
target_link_libraries(robogame-tool PRIVATE robogame_scip robogame_json robogame_files)
target_link_libraries(robogame-tool PRIVATE robogame_store)
target_link_libraries(robogame-tool PRIVATE robogame_leg_model robogame_leg_training)
target_compile_definitions(robogame-tool PRIVATE
  ROBOGAME_REPORT_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot_report.py")
target_link_libraries(robogame-tool PRIVATE robogame_face_file)
