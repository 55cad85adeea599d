#pragma once
// What every family of image kernels shares: the target's routes (the AVX2
// clones and hand-written AVX2 routes on x86-64, one build elsewhere), and
// the helpers that pick a route or pad an input. Internal to the kernels
// (firmware/core/src/kernels/); the interface is korevo/core/kernels.hpp.
//
// Each loop is written so that gcc vectorises it on the host and keeps it
// tight on the XScale: fixed trip counts through templates on the mask side,
// replicated borders built once in a padded copy, no branches on pixels
// where a select does.
#include "korevo/core/kernels.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <climits>
#include <cstdlib>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "korevo/core/median_network.hpp"
#include "korevo/core/primitives.hpp"

#if defined(__ARM_FEATURE_DSP)
#include <arm_acle.h>  // the compiler's own: ARMv5TE's 16 x 16 multiply-accumulate
#endif

// On x86-64 the hot kernels are compiled twice from this same source, for
// AVX2 and for the baseline, and the loader picks one at start-up (an ifunc).
// Everywhere else (the XScale), and with KOREVO_NO_CLONES (the fuzz preset:
// a quarter of the compile time), they are compiled once.
#if defined(__x86_64__) && defined(__linux__) && !defined(KOREVO_NO_CLONES)
#define KOREVO_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#define KOREVO_AVX2_DISPATCH 1  // a few kernels written for AVX2 by hand, chosen at run time
#include <immintrin.h>          // the compiler's own
#else
#define KOREVO_VECTOR_CLONES
#endif
#define KOREVO_INLINE [[gnu::always_inline]] inline

namespace korevo::kernels {
namespace {

// Some kernels take one route where loops vectorise (the host) and another
// on a core without a vector unit (the XScale): the same integers, each held
// to the definition by the reference tests on its own target.
#if defined(__SSE2__) || defined(__ARM_NEON) || defined(__AVX2__)
inline constexpr bool kVectorUnit = true;
#else
inline constexpr bool kVectorUnit = false;
#endif

// The smallest and largest of n >= 1 elements, which pick a filter's route
// (in Elem, so that the scan takes 16-bit lanes where there are vectors).
struct ValueRange {
  Elem lo, hi;
};
KOREVO_INLINE ValueRange value_range(const Elem* src, int n) {
  Elem lo = src[0], hi = src[0];
#pragma GCC unroll 4
  for (int i = 1; i < n; ++i) {
    lo = std::min(lo, src[i]);
    hi = std::max(hi, src[i]);
  }
  return {lo, hi};
}

// An input spanning at most 256 values as bytes above its minimum lo (the
// byte routes of MEDIAN and CONV).
[[maybe_unused]] KOREVO_INLINE void bytes_above(const Elem* src, int n, Elem lo, std::uint8_t* bytes) {
  for (int i = 0; i < n; ++i) bytes[i] = static_cast<std::uint8_t>(src[i] - lo);
}

// Copies src into dst with a border of `pad` replicated pixels on every side.
KOREVO_INLINE void pad_replicate(const Elem* src, int w, int h, int pad, Elem* dst) {
  const int pw = w + 2 * pad;
  for (int y = -pad; y < h + pad; ++y) {
    const Elem* row = src + std::clamp(y, 0, h - 1) * w;
    Elem* d = dst + (y + pad) * pw;
    for (int x = 0; x < pad; ++x) d[x] = row[0];
    std::copy(row, row + w, d + pad);
    for (int x = 0; x < pad; ++x) d[pad + w + x] = row[w - 1];
  }
}

#if defined(KOREVO_AVX2_DISPATCH)
// Whether this processor runs the hand-written AVX2 routes (asked once).
inline bool has_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
}
#endif

}  // namespace
}  // namespace korevo::kernels
