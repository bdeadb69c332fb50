# What the robogame and robogame-rig executables share as processes: exit codes and the stop signals.
add_library(robogame_process STATIC stop_signals.cpp ignored_signals.cpp)
target_link_libraries(robogame_process PRIVATE robogame_warnings)
