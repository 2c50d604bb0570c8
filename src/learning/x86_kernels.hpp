#pragma once
// Private to src/learning: whether this build carries the AVX2 + FMA kernels (GCC or Clang on
// x86) and whether the CPU it runs on can execute them. The GP's forward substitution and the
// posterior's panel kernels choose by the same test.

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#include <immintrin.h>
#define HAPTIC_EXPLORATION_X86_KERNELS 1
#endif

namespace haptic_exploration::detail {

/// True when the build has the x86 kernels and the running CPU has AVX2 and FMA.
inline bool cpuHasAvx2Fma() {
#if defined(HAPTIC_EXPLORATION_X86_KERNELS)
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

}  // namespace haptic_exploration::detail
