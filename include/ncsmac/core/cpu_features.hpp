// Whether this build has the AVX2 code paths and the CPU runs them. The paths are compiled on
// x86-64 only (GCC's target attribute and <immintrin.h>); on any other architecture the
// portable paths run, and each pair gives the same bits (tests/core, tests/mac, tests/sim run
// both where they can).
#pragma once

#if defined(__x86_64__)
#define NCSMAC_AVX2_PATHS 1
#endif

namespace ncsmac {

inline bool cpu_has_avx2() {
#ifdef NCSMAC_AVX2_PATHS
  return __builtin_cpu_supports("avx2") != 0;
#else
  return false;
#endif
}

}  // namespace ncsmac
