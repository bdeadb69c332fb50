# libFuzzer target for DriveBus's CAN frame handling (fuzz preset; scripts/fuzz runs it), against the rig's
# emulated drives. Seeds in corpus/: the drives' frames of a recorded bring-up (make_drive_seed), and faults.
if(ROBOGAME_BUILD_FUZZ)
  add_executable(fuzz_drive fuzz_drive.cpp)
  target_link_libraries(fuzz_drive PRIVATE robogame_drive robogame_emu_drives robogame_warnings)
  target_compile_options(fuzz_drive PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_drive PRIVATE -fsanitize=fuzzer)
endif()
if(ROBOGAME_BUILD_FUZZ)
  add_executable(make_drive_seed make_drive_seed.cpp)
  target_link_libraries(make_drive_seed PRIVATE robogame_drive robogame_emu_drives robogame_warnings)
endif()
