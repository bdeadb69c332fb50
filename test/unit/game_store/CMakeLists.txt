# In the cross runs too: joining the store's writer thread under qemu-user hung only with the cross
# toolchain's loader, not with the multiarch one (docs/ARCHITECTURE.md, "Build").
robogame_add_test(game_store_test SOURCES game_recorder_test.cpp
                  LIBS robogame_game_store robogame_service robogame_alloc_counter robogame_fault_vfs)

# The service as a process (fork + exec of robogame): SIGTERM commits and closes the store before exit 0.
robogame_add_test(service_store_test SOURCES service_store_test.cpp LIBS robogame_store robogame_child_process LABELS host)
if(TARGET service_store_test)
  target_compile_definitions(service_store_test PRIVATE ROBOGAME_BIN="$<TARGET_FILE:robogame>"
                                                       ROBOGAME_TOOL="$<TARGET_FILE:robogame-tool>")
  add_dependencies(service_store_test robogame robogame-tool)
endif()
