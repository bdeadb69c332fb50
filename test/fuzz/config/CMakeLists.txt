# libFuzzer target for the configuration loader from text (fuzz preset; scripts/fuzz runs it). Seeds in
# corpus/: the shipped configuration cut into its tables, and small bad files.
if(ROBOGAME_BUILD_FUZZ)
  add_executable(fuzz_config fuzz_config.cpp)
  target_link_libraries(fuzz_config PRIVATE robogame_config robogame_warnings)
  target_compile_options(fuzz_config PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer)
endif()
