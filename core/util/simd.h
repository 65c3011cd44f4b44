// SIMD on x86-64, one mechanism for the whole project: a function is compiled for a wider
// instruction set with GCC's target attribute (FSLAB_TARGET_*) and chosen at run time by
// simd::cpuLevel(), once per call of the work it does, never per pixel. The build stays
// baseline x86-64, so the binaries run on any x86-64 CPU.
//
// Why not target_clones: the floor matcher's kernel is written in AVX2 intrinsics, which
// the baseline clone of a target_clones function cannot compile; and an explicit check
// lets a caller force the portable path (MatchOptions::vectorised), so that tests compare
// the paths on one machine. Code that relies on the compiler's vectoriser (the objects'
// row matcher) writes its body once, always inline, and has one target wrapper per level.
// Files compiled for more than the baseline keep -ffp-contract=off where results must be
// bit-identical on every level (x86-64-v4 and AVX2 imply FMA for GCC otherwise).
#pragma once

namespace fslab::simd {

#if defined(__x86_64__) && defined(__GNUC__)
#define FSLAB_SIMD_X86 1
#define FSLAB_TARGET_AVX2 __attribute__((target("avx2")))
#if !defined(__clang__)
#define FSLAB_SIMD_X86_64_V4 1
#define FSLAB_TARGET_X86_64_V4 __attribute__((target("arch=x86-64-v4")))
#endif
#endif

// A body written once for every level (or for scalars and vectors alike), inlined into
// each caller so that the caller's target compiles it.
#if defined(__GNUC__)
#define FSLAB_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define FSLAB_ALWAYS_INLINE inline
#endif

enum class Level {
  kBaseline,  // x86-64 (SSE2), or not x86
  kAvx2,      // AVX2
  kX86_64_v4  // AVX-512 F/BW/CD/DQ/VL (with AVX2)
};

// The widest level this CPU runs, checked once.
inline Level cpuLevel() {
#ifdef FSLAB_SIMD_X86
  static const Level level = [] {
#ifdef FSLAB_SIMD_X86_64_V4
    if (__builtin_cpu_supports("x86-64-v4")) return Level::kX86_64_v4;
#endif
    return __builtin_cpu_supports("avx2") ? Level::kAvx2 : Level::kBaseline;
  }();
  return level;
#else
  return Level::kBaseline;
#endif
}

inline bool cpuHasAvx2() { return cpuLevel() != Level::kBaseline; }

}  // namespace fslab::simd
