# URG-04LX emulator on a pty (library for tests and the rig) and the preload shim that makes a pty
# acceptable to libserialport (see pty_shim.c and docs/laser.md).
add_library(robogame_urg_emulator STATIC urg_emulator.cpp laser_csv_scene.cpp)
target_link_libraries(robogame_urg_emulator PUBLIC robogame_scip Threads::Threads
                      PRIVATE robogame_line_reader robogame_warnings util)

# Built without sanitizers: it is preloaded in front of the sanitizer runtimes' users (see pty_shim.c).
add_library(robogame_pty_shim SHARED pty_shim.c)
target_compile_options(robogame_pty_shim PRIVATE -fno-sanitize=all -Wall -Wextra
                                                  $<$<BOOL:${ROBOGAME_WERROR}>:-Werror>)
target_link_options(robogame_pty_shim PRIVATE -fno-sanitize=all)
target_link_libraries(robogame_pty_shim PRIVATE dl)

# What a test that opens an emulated port through libserialport needs in its environment.
set(shim_file ${CMAKE_CURRENT_BINARY_DIR}/${CMAKE_SHARED_LIBRARY_PREFIX}robogame_pty_shim${CMAKE_SHARED_LIBRARY_SUFFIX})
set_target_properties(robogame_pty_shim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set(ROBOGAME_PTY_PRELOAD "${shim_file}")
if(ROBOGAME_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan_runtime
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  # ASan must be the first object in the library list, so it is named before the shim.
  set(ROBOGAME_PTY_PRELOAD "${asan_runtime}:${shim_file}")
endif()
set(ROBOGAME_PTY_PRELOAD "${ROBOGAME_PTY_PRELOAD}" CACHE INTERNAL "LD_PRELOAD value for pty-backed tests")
