# libFuzzer target for the SCIP decoder: configure with the `fuzz` preset (clang, ROBOGAME_BUILD_FUZZ=ON)
# and run scripts/fuzz. The seed corpus is corpus/ (real replies, scans, garbage).
if(ROBOGAME_BUILD_FUZZ)
  add_executable(fuzz_scip fuzz_scip.cpp)
  target_link_libraries(fuzz_scip PRIVATE robogame_scip robogame_warnings)
  target_compile_options(fuzz_scip PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_scip PRIVATE -fsanitize=fuzzer)
endif()
