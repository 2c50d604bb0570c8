#pragma once
// Private to the core library: whether this build carries the x86 kernels (GCC or Clang on x86)
// and whether the CPU it runs on can execute them. The library is built for baseline x86-64
// (SSE2); the GP's forward substitution and the posterior's panel kernels (AVX2 + FMA) and the
// map's per-point pass (AVX2) choose a variant at run time by these tests.

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#include <immintrin.h>
#define HAPTIC_EXPLORATION_X86_KERNELS 1
#endif

namespace haptic_exploration::detail {

/// True when the build has the x86 kernels and the running CPU has AVX2.
inline bool cpuHasAvx2() {
#if defined(HAPTIC_EXPLORATION_X86_KERNELS)
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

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
