# libFuzzer target for the store's start-up: a mutated database file opened and checked (fuzz preset;
# scripts/fuzz runs it). Seeds in corpus/: a small store written by make_store_seed, and damaged copies.
if(ROBOGAME_BUILD_FUZZ)
  add_executable(fuzz_store fuzz_store.cpp)
  target_link_libraries(fuzz_store PRIVATE robogame_store robogame_warnings)
  target_compile_options(fuzz_store PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_store PRIVATE -fsanitize=fuzzer)
  add_executable(make_store_seed make_store_seed.cpp)
  target_link_libraries(make_store_seed PRIVATE robogame_store robogame_warnings)
endif()
