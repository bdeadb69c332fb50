robogame_add_test(store_test SOURCES store_test.cpp LIBS robogame_store robogame_alloc_counter)
robogame_add_test(store_fault_test SOURCES fault_test.cpp LIBS robogame_store robogame_fault_vfs)
robogame_add_test(store_corrupt_test SOURCES corrupt_test.cpp LIBS robogame_store)
if(TARGET store_corrupt_test)
  target_compile_definitions(store_corrupt_test PRIVATE ROBOGAME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The kill -9 loop (its child is a fork of the test process). Label crash (not unit): it forks, so it stays
# out of the cross runs under qemu-user.
robogame_add_test(store_crash_test SOURCES crash_test.cpp LIBS robogame_store LABELS crash)

# Label tool (not unit): it runs the robogame-tool binary, which under a cross build needs the emulator.
robogame_add_test(store_tool_test SOURCES tool_test.cpp LIBS robogame_store LABELS tool)
if(TARGET store_tool_test)
  target_compile_definitions(store_tool_test PRIVATE ROBOGAME_TOOL="$<TARGET_FILE:robogame-tool>")
  add_dependencies(store_tool_test robogame-tool)
endif()

robogame_add_test(store_config_test SOURCES config_section_test.cpp LIBS robogame_config)
