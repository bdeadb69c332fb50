# The whole laser receive path (driver + libserialport + codec) against the emulator in a child process:
# system calls and CPU time per scan, CPU while unplugged. Run through scripts/bench-laser (it needs the
# pty shim preloaded, and valgrind/strace for the instruction and system-call counts).
if(ROBOGAME_BUILD_BENCH)
  add_executable(bench_laser_path bench_laser_path.cpp)
  target_link_libraries(bench_laser_path PRIVATE robogame_cli robogame_urg robogame_urg_emulator robogame_warnings)
  add_dependencies(bench_laser_path robogame_pty_shim)
endif()
