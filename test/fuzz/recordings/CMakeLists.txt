# libFuzzer target for the readers of laser recordings and ground truth (fuzz preset; scripts/fuzz runs it).
# Seeds in corpus/: the heads of the recordings in test/data/laser, one file per reader.
if(ROBOGAME_BUILD_FUZZ)
  add_executable(fuzz_recordings fuzz_recordings.cpp)
  target_link_libraries(fuzz_recordings PRIVATE robogame_recordings robogame_warnings)
  target_compile_options(fuzz_recordings PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_recordings PRIVATE -fsanitize=fuzzer)
endif()
