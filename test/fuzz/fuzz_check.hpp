#pragma once
// The fuzz targets' property check: prints the failed condition with its file and line (so that a finding
// says which property broke, not only where it aborted) and aborts, which libFuzzer reports as a crash.

#include <cstdio>
#include <cstdlib>

#define FUZZ_CHECK(condition)                                                               \
  do {                                                                                      \
    if (!(condition)) {                                                                     \
      std::fprintf(stderr, "%s:%d: property failed: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                         \
    }                                                                                       \
  } while (false)
