// The harnesses' oracle failures: the broken rule is printed, then abort() (libFuzzer saves the
// input as a crash-* file).
#pragma once

#include <cstdio>
#include <cstdlib>

#define TRAJMICRO_FUZZ_CHECK(condition)                                                        \
  do {                                                                                         \
    if (!(condition)) {                                                                        \
      std::fprintf(stderr, "%s:%d: fuzz oracle failed: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                            \
    }                                                                                          \
  } while (false)
