# libFuzzer target for the operator's control protocol (fuzz preset; scripts/fuzz runs it). Seeds in corpus/:
# every request of docs/service.md and refused variants.
if(ROBOGAME_BUILD_FUZZ)
  add_executable(fuzz_control fuzz_control.cpp)
  target_link_libraries(fuzz_control PRIVATE robogame_service robogame_warnings)
  target_compile_options(fuzz_control PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_control PRIVATE -fsanitize=fuzzer)
endif()
