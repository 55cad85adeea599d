// Image kernels. Each loop is written so that gcc vectorises it on the host and
// keeps it tight on the XScale: fixed trip counts through templates on the mask
// side, replicated borders built once in a padded copy, no branches on pixels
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

template <int K, bool IsMax>
KOREVO_INLINE void max_min(const Elem* padded, int w, int h, Elem* out, Elem* tmp) {
  const int pw = w + K - 1, ph = h + K - 1;
  for (int r = 0; r < ph; ++r) {  // horizontal pass: ph rows of w
    const Elem* p = padded + r * pw;
    Elem* t = tmp + r * w;
    for (int x = 0; x < w; ++x) {
      Elem m = p[x];
      for (int d = 1; d < K; ++d) m = IsMax ? std::max(m, p[x + d]) : std::min(m, p[x + d]);
      t[x] = m;
    }
  }
  for (int y = 0; y < h; ++y) {  // vertical pass
    const Elem* t = tmp + y * w;
    Elem* o = out + y * w;
    for (int x = 0; x < w; ++x) {
      Elem m = t[x];
      for (int d = 1; d < K; ++d) m = IsMax ? std::max(m, t[x + d * w]) : std::min(m, t[x + d * w]);
      o[x] = m;
    }
  }
}

// floor(sum / n + 1/2), computed as an unsigned division by a constant, which
// compilers turn into a multiply (the XScale has no divide instruction).
template <int K>
KOREVO_INLINE void mean(const Elem* padded, int w, int h, Elem* out, std::int32_t* vs) {
  constexpr std::uint32_t n = K * K;
  constexpr std::uint32_t bias = 2 * n * 32768u + n;  // makes the numerator non-negative
  const int pw = w + K - 1;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < pw; ++x) {
      std::int32_t s = 0;
      for (int d = 0; d < K; ++d) s += padded[(y + d) * pw + x];
      vs[x] = s;
    }
    Elem* o = out + y * w;
    for (int x = 0; x < w; ++x) {
      std::int32_t s = 0;
      for (int d = 0; d < K; ++d) s += vs[x + d];
      const std::uint32_t num = static_cast<std::uint32_t>(2 * s) + bias;
      o[x] = static_cast<Elem>(static_cast<std::int32_t>(num / (2 * n)) - 32768);
    }
  }
}

// Standard deviation of the window, rounded to the nearest integer:
//   r = floor(sqrt(var) + 1/2),  var = (n S2 - S1^2) / n^2.
// With Q = floor(4 (n S2 - S1^2) / n^2), r is the largest integer with
// (2r - 1)^2 <= Q, that is r = (isqrt(Q) + 1) / 2. Small Q (every image's
// windows up to a deviation of 63) comes from a table; larger Q takes 16 or 17
// fixed bit-by-bit steps, so that the time never depends on the data by more
// than that (the cost profile charges a fixed cost per pixel).
// When every |element| < 32768 / n, 4 n S2 fits in 32 bits and the whole
// computation stays in 32 bits (no 64-bit division, a library call on the
// XScale); other inputs take 64 bits. Both give the same result.
inline constexpr std::uint32_t kSqrtTableSize = 16384;
struct SqrtTable {
  std::uint8_t root[kSqrtTableSize];
};
constexpr SqrtTable make_sqrt_table() {
  SqrtTable t{};
  std::uint32_t r = 0;
  for (std::uint32_t q = 0; q < kSqrtTableSize; ++q) {
    while ((r + 1) * (r + 1) <= q) ++r;
    t.root[q] = static_cast<std::uint8_t>(r);
  }
  return t;
}
constexpr SqrtTable kSqrtTable = make_sqrt_table();

// The sums of each padded column over the K rows of output row y's windows.
template <int K, typename U>
KOREVO_INLINE void column_sums(const Elem* padded, int pw, int y, std::int32_t* vs1, U* vs2) {
  for (int x = 0; x < pw; ++x) {
    std::int32_t s1 = 0;
    U s2 = 0;
    for (int d = 0; d < K; ++d) {
      const std::int32_t v = padded[(y + d) * pw + x];
      s1 += v;
      s2 += static_cast<U>(v * v);
    }
    vs1[x] = s1;
    vs2[x] = s2;
  }
}

template <int K, typename U>  // U: std::uint32_t (narrow inputs) or std::uint64_t
KOREVO_INLINE void stdv_rows(const Elem* padded, int w, int h, Elem* out, std::int32_t* vs1, U* vs2) {
  using S = std::make_signed_t<U>;
  constexpr U n = K * K;
  const int pw = w + K - 1;
  for (int y = 0; y < h; ++y) {
    column_sums<K>(padded, pw, y, vs1, vs2);
    Elem* o = out + y * w;
    for (int x = 0; x < w; ++x) {
      S s1 = 0;
      U s2 = 0;
      for (int d = 0; d < K; ++d) {
        s1 += vs1[x + d];
        s2 += vs2[x + d];
      }
      const U q = 4 * (n * s2 - static_cast<U>(s1 * s1)) / (n * n);  // n S2 >= S1^2
      U root = 0;                                                    // isqrt(q)
      if (q < kSqrtTableSize) {
        root = kSqrtTable.root[q];
      } else {  // bit by bit: a fixed number of steps, whatever the data
        for (int bit = sizeof(U) == 4 ? 15 : 16; bit >= 0; --bit) {
          const U candidate = root | (U{1} << bit);
          if (candidate * candidate <= q) root = candidate;
        }
      }
      o[x] = static_cast<Elem>(std::min<U>((root + 1) / 2, kElemMax));
    }
  }
}

// The robot's narrow STDV (every |element| < 32768 / n), the same integers
// as stdv_rows: the column sums carried down the image (a row in, a row
// out) and the window's sums carried along the row (a column in, a column
// out), so that a pixel costs about the same at every side; the root from
// the table (deviations up to 63 directly, up to 127 from a quarter of the
// argument), beyond by bits.
template <int K>
KOREVO_INLINE void stdv_rows_sliding(const Elem* padded, int w, int h, Elem* out, std::int32_t* vs1,
                                     std::uint32_t* vs2) {
  constexpr std::uint32_t n = K * K;
  const int pw = w + K - 1;
  // Column sums of rows 0, 0, 1, ..., K - 2: row 0 twice, so that row 0's
  // step (row K - 1 in, "row -1" = row 0 out) is the same as every other's.
  for (int x = 0; x < pw; ++x) {
    const std::int32_t first = padded[x];
    std::int32_t s1 = first;
    std::uint32_t s2 = static_cast<std::uint32_t>(first * first);
    for (int d = 0; d < K - 1; ++d) {
      const std::int32_t v = padded[d * pw + x];
      s1 += v;
      s2 += static_cast<std::uint32_t>(v * v);
    }
    vs1[x] = s1;
    vs2[x] = s2;
  }
  for (int y = 0; y < h; ++y) {
    // Row y + K - 1 in, row y - 1 out: each column's sums are brought down
    // just before the window reaches it, in the same loop.
    const Elem* in = padded + (y + K - 1) * pw;
    const Elem* gone = padded + (y > 0 ? y - 1 : 0) * pw;
    auto bring_down = [&](int x) {
      const std::int32_t a = in[x], b = gone[x];
      vs1[x] += a - b;
      vs2[x] += static_cast<std::uint32_t>((a - b) * (a + b));  // a^2 - b^2, modulo 2^32
    };
    std::int32_t s1 = 0;
    std::uint32_t s2 = 0;
    for (int d = 0; d < K - 1; ++d) {
      bring_down(d);
      s1 += vs1[d];
      s2 += vs2[d];
    }
    Elem* o = out + y * w;
    for (int x = 0; x < w; ++x) {
      bring_down(x + K - 1);
      s1 += vs1[x + K - 1];
      s2 += vs2[x + K - 1];
      const std::uint32_t q = 4 * (n * s2 - static_cast<std::uint32_t>(s1 * s1)) / (n * n);
      std::uint32_t root = 0;  // isqrt(q)
      if (q < kSqrtTableSize) {
        root = kSqrtTable.root[q];
      } else if (q < 4 * kSqrtTableSize) {  // isqrt(q) is 2 isqrt(q / 4) or one more (deviations 64 to 127)
        root = 2 * kSqrtTable.root[q >> 2];
        root += (root + 1) * (root + 1) <= q;
      } else {
        for (int bit = 15; bit >= 0; --bit) {
          const std::uint32_t candidate = root | (std::uint32_t{1} << bit);
          if (candidate * candidate <= q) root = candidate;
        }
      }
      o[x] = static_cast<Elem>(std::min<std::uint32_t>((root + 1) / 2, kElemMax));
      s1 -= vs1[x];
      s2 -= vs2[x];
    }
  }
}

// The robot's wide STDV (some |element| >= 32768 / n): the same integers as
// stdv_rows in 64 bits, without its 64-bit division, a library call on the
// XScale whose time depends on the operands. With X = n S2 - S1^2,
// isqrt(floor(4X / n^2)) = floor(isqrt(4X) / n), so the root is taken of 4X
// (below 2^44) in 23 fixed steps and the division is by n, in 32 bits: the
// time does not depend on the data.
template <int K>
KOREVO_INLINE void stdv_rows_wide_nodiv(const Elem* padded, int w, int h, Elem* out, std::int32_t* vs1,
                                        std::uint64_t* vs2) {
  constexpr std::uint32_t n = K * K;
  const int pw = w + K - 1;
  for (int y = 0; y < h; ++y) {
    column_sums<K>(padded, pw, y, vs1, vs2);
    Elem* o = out + y * w;
    for (int x = 0; x < w; ++x) {
      std::int32_t s1 = 0;
      std::uint64_t s2 = 0;
      for (int d = 0; d < K; ++d) {
        s1 += vs1[x + d];
        s2 += vs2[x + d];
      }
      std::uint64_t rest = 4 * (n * s2 - static_cast<std::uint64_t>(std::int64_t{s1} * s1));
      std::uint64_t root = 0;  // isqrt(4X) by the remainder method
      for (std::uint64_t one = std::uint64_t{1} << 44; one != 0; one >>= 2) {
        if (rest >= root + one) {
          rest -= root + one;
          root = (root >> 1) + one;
        } else {
          root >>= 1;
        }
      }
      const std::uint32_t r = (static_cast<std::uint32_t>(root) / n + 1) / 2;
      o[x] = static_cast<Elem>(std::min<std::uint32_t>(r, kElemMax));
    }
  }
}

#if defined(__x86_64__)
// Column sums of the first K padded rows (y = 0), and the step that moves
// them down a row: row y + K - 1 in, row y - 1 out.
template <int K>
KOREVO_INLINE void column_sums_first(const Elem* padded, int pw, std::int32_t* vs1, std::uint32_t* vs2) {
  for (int x = 0; x < pw; ++x) {
    std::int32_t s1 = 0;
    std::uint32_t s2 = 0;
    for (int d = 0; d < K; ++d) {
      const std::int32_t v = padded[d * pw + x];
      s1 += v;
      s2 += static_cast<std::uint32_t>(v * v);
    }
    vs1[x] = s1;
    vs2[x] = s2;
  }
}
template <int K>
KOREVO_INLINE void column_sums_down(const Elem* padded, int pw, int y, std::int32_t* vs1, std::uint32_t* vs2) {
  const Elem* in = padded + (y + K - 1) * pw;
  const Elem* gone = padded + (y - 1) * pw;
  for (int x = 0; x < pw; ++x) {
    const std::int32_t a = in[x], b = gone[x];
    vs1[x] += a - b;
    vs2[x] += static_cast<std::uint32_t>(a * a) - static_cast<std::uint32_t>(b * b);
  }
}

// The host's portable narrow STDV (rows under 32 pixels, or no AVX2;
// stdv_avx2_narrow below otherwise), the same integers as stdv_rows by
// another route (tests/core/test_kernels_reference.cpp holds both to the
// definition): the column sums carried down the image (a row in, a row out)
// instead of summed again, and every square root taken bit by bit without a
// branch, so that the whole row vectorises. With every |element| <= 255
// (camera images and most filters of them), 4 var <= 4 * 255^2 and the root
// has 9 bits, so `Bits` = 9 steps do; 16 cover every narrow input. The robot
// keeps stdv_rows_sliding, whose table is faster there and whose cost the
// profile was estimated on.
template <int K, int Bits>
KOREVO_INLINE void stdv_rows_running(const Elem* padded, int w, int h, Elem* out, std::int32_t* vs1,
                                     std::uint32_t* vs2) {
  constexpr std::uint32_t n = K * K;
  const int pw = w + K - 1;
  column_sums_first<K>(padded, pw, vs1, vs2);
  for (int y = 0; y < h; ++y) {
    if (y > 0) column_sums_down<K>(padded, pw, y, vs1, vs2);
    Elem* o = out + y * w;
    for (int x = 0; x < w; ++x) {
      std::int32_t s1 = 0;
      std::uint32_t s2 = 0;
      for (int d = 0; d < K; ++d) {
        s1 += vs1[x + d];
        s2 += vs2[x + d];
      }
      const std::uint32_t q = 4 * (n * s2 - static_cast<std::uint32_t>(s1 * s1)) / (n * n);
      std::uint32_t root = 0;  // isqrt(q) < 2^Bits
      for (int bit = Bits - 1; bit >= 0; --bit) {
        const std::uint32_t candidate = root | (std::uint32_t{1} << bit);
        root = candidate * candidate <= q ? candidate : root;
      }
      o[x] = static_cast<Elem>(std::min<std::uint32_t>((root + 1) / 2, kElemMax));
    }
  }
}
#endif

// Runs a compile-time network on v as straight-line min/max code. Everything
// is forced inline: a call would leave the AVX2 clone.
template <const auto& Net>
struct NetworkCode {
  template <int I, typename T>
  [[gnu::always_inline]] static inline void step(T* v) {
    constexpr median_net::Step s = Net.steps[I];
    if constexpr (s.kind == median_net::Kind::MinOnly) {
      v[s.a] = std::min(v[s.a], v[s.b]);
    } else if constexpr (s.kind == median_net::Kind::MaxOnly) {
      v[s.b] = std::max(v[s.a], v[s.b]);
    } else {
      const T lo = std::min(v[s.a], v[s.b]);
      v[s.b] = std::max(v[s.a], v[s.b]);
      v[s.a] = lo;
    }
  }
  template <int Start, typename T, std::size_t... I>
  [[gnu::always_inline]] static inline void chunk(T* v, std::index_sequence<I...>) {
    (step<Start + static_cast<int>(I)>(v), ...);
  }
  // In chunks of 128 steps: compilers limit the length of one fold.
  template <int Start = 0, typename T>
  [[gnu::always_inline]] static inline void run(T* v) {
    constexpr int n = Net.count - Start < 128 ? Net.count - Start : 128;
    chunk<Start>(v, std::make_index_sequence<n>{});
    if constexpr (Start + n < Net.count) run<Start + n>(v);
  }
};

// MEDIAN, 3x3 and 5x5: each output row first sorts every column of its K rows
// (shared by the K windows that contain the column, vectorised across
// columns), then each pixel merges its K sorted columns with a pruned network
// (median_network.hpp: 22 and 152 min/max operations instead of 38 and 204).
// 7x7 runs the direct 592-operation network on the window: its merge network
// (372 operations) keeps too many values alive and spills, and ran 3x slower.
template <int K>
struct Median {
  static constexpr auto column_sort = median_net::build_sort<K>();
  static constexpr auto merge = median_net::build_columns_median<K>();
  static constexpr auto direct = median_net::build<K * K>();

  [[gnu::always_inline]] static inline void run(const Elem* __restrict padded, int w, int h, Elem* __restrict out,
                                                Elem* __restrict columns) {
    const int pw = w + K - 1;
    if constexpr (K == 7) {
      for (int y = 0; y < h; ++y) {
        Elem* o = out + y * w;
        for (int x = 0; x < w; ++x) {
          Elem v[K * K];
          for (int dy = 0; dy < K; ++dy)
            for (int dx = 0; dx < K; ++dx) v[dy * K + dx] = padded[(y + dy) * pw + x + dx];
          NetworkCode<direct>::run(v);
          o[x] = v[direct.out];
        }
      }
      return;
    }
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < pw; ++x) sort_column(padded, pw, y, x, columns);
      Elem* o = out + y * w;
      for (int x = 0; x < w; ++x) o[x] = merge_columns(columns, pw, x);
    }
  }
  // columns[r * pw + x]: the r-th smallest of column x of the K rows from y.
  template <typename T>
  [[gnu::always_inline]] static inline void sort_column(const T* __restrict padded, int pw, int y, int x,
                                                        T* __restrict columns) {
    T c[K];
#pragma GCC unroll 8
    for (int r = 0; r < K; ++r) c[r] = padded[(y + r) * pw + x];
    NetworkCode<column_sort>::run(c);
#pragma GCC unroll 8
    for (int r = 0; r < K; ++r) columns[r * pw + x] = c[column_sort.rank_slot[r]];
  }
  // The median of the window whose sorted columns are x .. x + K - 1.
  template <typename T>
  [[gnu::always_inline]] static inline T merge_columns(const T* __restrict columns, int pw, int x) {
    T v[K * K];
#pragma GCC unroll 8
    for (int c = 0; c < K; ++c)
#pragma GCC unroll 8
      for (int r = 0; r < K; ++r) v[c * K + r] = columns[r * pw + x + c];
    NetworkCode<merge>::run(v);
    return v[merge.out];
  }
};

// CONV: out = floor(sum / 16 + 1/2), saturated. With a vector unit, 3x3
// and 5x5 accumulate each pixel in a register; 7x7 (49 terms, too many to
// unroll) accumulates whole rows term by term, which vectorises for any size.
template <int K>
KOREVO_INLINE void convolve_vector(const Elem* padded, int w, int h, const std::int8_t* coef, Elem* out,
                                   std::int32_t* acc) {
  std::int32_t c[K * K];
  for (int i = 0; i < K * K; ++i) c[i] = coef[i];
  const int pw = w + K - 1;
  for (int y = 0; y < h; ++y) {
    Elem* o = out + y * w;
    if constexpr (K <= 5) {
      for (int x = 0; x < w; ++x) {
        std::int32_t s = 0;
        for (int dy = 0; dy < K; ++dy)
          for (int dx = 0; dx < K; ++dx) s += c[dy * K + dx] * padded[(y + dy) * pw + x + dx];
        o[x] = sat_elem((s + 8) >> kMaskCoefShift);
      }
    } else {
      for (int x = 0; x < w; ++x) acc[x] = 8;
      for (int dy = 0; dy < K; ++dy)
        for (int dx = 0; dx < K; ++dx) {
          const std::int32_t k = c[dy * K + dx];
          const Elem* row = padded + (y + dy) * pw + dx;
          for (int x = 0; x < w; ++x) acc[x] += k * row[x];
        }
      for (int x = 0; x < w; ++x) o[x] = sat_elem(acc[x] >> kMaskCoefShift);
    }
  }
}

// acc + a * b on 16-bit operands: SMLABB where the core has it (one
// instruction, one cycle on the XScale, against MLA's two), which gcc does
// not always pick by itself. Unused where the vector route is taken.
[[maybe_unused]] KOREVO_INLINE std::int32_t mac16(std::int32_t acc, std::int16_t a, std::int16_t b) {
#if defined(__ARM_FEATURE_DSP)
  return __smlabb(a, b, acc);
#else
  return acc + a * b;
#endif
}

// Without a vector unit: four output pixels at a time in registers, so that
// each pixel of a row and each coefficient is loaded once for the four, and
// every product is a 16 x 16 multiply-accumulate. 49 products of int16 by
// int8 stay within 32 bits.
template <int K>
KOREVO_INLINE void convolve_scalar(const Elem* padded, int w, int h, const std::int8_t* coef, Elem* out) {
  std::int16_t c[K * K];
  for (int i = 0; i < K * K; ++i) c[i] = coef[i];
  const int pw = w + K - 1;
  for (int y = 0; y < h; ++y) {
    Elem* o = out + y * w;
    const Elem* top = padded + y * pw;
    int x = 0;
    for (; x + 4 <= w; x += 4) {
      std::int32_t a0 = 8, a1 = 8, a2 = 8, a3 = 8;
      for (int dy = 0; dy < K; ++dy) {
        const Elem* r = top + dy * pw + x;
        const std::int16_t* k = c + dy * K;
        Elem p0 = r[0], p1 = r[1], p2 = r[2];
#pragma GCC unroll 7
        for (int dx = 0; dx < K; ++dx) {
          const Elem p3 = r[dx + 3];
          const std::int16_t kk = k[dx];
          a0 = mac16(a0, kk, p0);
          a1 = mac16(a1, kk, p1);
          a2 = mac16(a2, kk, p2);
          a3 = mac16(a3, kk, p3);
          p0 = p1;
          p1 = p2;
          p2 = p3;
        }
      }
      o[x] = sat_elem(a0 >> kMaskCoefShift);
      o[x + 1] = sat_elem(a1 >> kMaskCoefShift);
      o[x + 2] = sat_elem(a2 >> kMaskCoefShift);
      o[x + 3] = sat_elem(a3 >> kMaskCoefShift);
    }
    for (; x < w; ++x) {
      std::int32_t a = 8;
      for (int dy = 0; dy < K; ++dy) {
        const Elem* r = top + dy * pw + x;
        const std::int16_t* k = c + dy * K;
#pragma GCC unroll 7
        for (int dx = 0; dx < K; ++dx) a = mac16(a, k[dx], r[dx]);
      }
      o[x] = sat_elem(a >> kMaskCoefShift);
    }
  }
}

#if defined(KOREVO_AVX2_DISPATCH)
// CONV with AVX2's 16 x 16 -> 32 multiply-add of pairs (VPMADDWD), which
// gcc does not find by itself: two neighbouring taps of a mask row for 16
// output pixels in two instructions, the row's odd last tap paired with a
// zero. Exact: a pair's sum and the 49 terms fit 32 bits (|p| <= 2^15,
// |k| <= 2^7), so the order of the additions does not matter. Columns past
// the last multiple of 16 take the portable route.
// Output pixels [from, w) of row y by the definition: the vector routes' tails.
template <int K>
void convolve_columns(const Elem* padded, int w, int y, int from, const std::int8_t* coef, Elem* o) {
  const int pw = w + K - 1;
  for (int x = from; x < w; ++x) {
    std::int32_t a = 8;
    for (int dy = 0; dy < K; ++dy)
      for (int dx = 0; dx < K; ++dx) a += coef[dy * K + dx] * padded[(y + dy) * pw + x + dx];
    o[x] = sat_elem(a >> kMaskCoefShift);
  }
}

template <int K>
__attribute__((target("avx2"))) void convolve_pairs_avx2(const Elem* padded, int w, int h, const std::int8_t* coef,
                                                         Elem* out) {
  constexpr int kPairs = (K + 1) / 2;
  __m256i taps[K][kPairs];
  for (int dy = 0; dy < K; ++dy)
    for (int j = 0; j < kPairs; ++j) {
      const int dx = 2 * j;
      const std::uint32_t lo = static_cast<std::uint16_t>(std::int16_t{coef[dy * K + dx]});
      const std::uint32_t hi = dx + 1 < K ? static_cast<std::uint16_t>(std::int16_t{coef[dy * K + dx + 1]}) : 0u;
      taps[dy][j] = _mm256_set1_epi32(static_cast<int>(lo | hi << 16));
    }
  const int pw = w + K - 1;
  const int blocked = w / 16 * 16;
  const __m256i half = _mm256_set1_epi32(8);
  for (int y = 0; y < h; ++y) {
    Elem* o = out + y * w;
    for (int x = 0; x < blocked; x += 16) {
      __m256i acc_lo = half, acc_hi = half;  // pixels 0-3 and 8-11; 4-7 and 12-15 (the unpacks' lanes)
      for (int dy = 0; dy < K; ++dy) {
        const Elem* r = padded + (y + dy) * pw + x;
        for (int j = 0; j < kPairs; ++j) {
          const int dx = 2 * j;
          const __m256i a = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r + dx));
          const __m256i b =
              dx + 1 < K ? _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r + dx + 1)) : _mm256_setzero_si256();
          acc_lo = _mm256_add_epi32(acc_lo, _mm256_madd_epi16(_mm256_unpacklo_epi16(a, b), taps[dy][j]));
          acc_hi = _mm256_add_epi32(acc_hi, _mm256_madd_epi16(_mm256_unpackhi_epi16(a, b), taps[dy][j]));
        }
      }
      // floor(sum / 16 + 1/2), saturated to 16 bits, back in pixel order.
      const __m256i packed =
          _mm256_packs_epi32(_mm256_srai_epi32(acc_lo, kMaskCoefShift), _mm256_srai_epi32(acc_hi, kMaskCoefShift));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(o + x), packed);
    }
    convolve_columns<K>(padded, w, y, blocked, coef, o);
  }
}

bool has_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
}

// The largest |sum| of mask row dy's terms over bytes: sum |c| * 255.
template <int K>
int mask_row_bound(const std::int8_t* coef, int dy) {
  int row = 0;
  for (int dx = 0; dx < K; ++dx) row += std::abs(int{coef[dy * K + dx]}) * 255;
  return row;
}

// CONV of an input spanning at most 256 values, 32 pixels a step: with
// m = lo + b (b a byte), S = sum c b + lo sum c, and the byte-by-byte
// multiply-add of pairs (VPMADDUBSW, b unsigned, c signed) gives two taps for
// 32 pixels in two instructions, twice VPMADDWD's pixels. Its 16-bit sums are
// exact while they stay within +-32767: a pair is at most 2 * 16 * 255, and
// mask rows are summed in 16 bits while the sum of their |c| * 255 does (one
// row of 7 at most 28,560), then widened. The caller checks the mask's bounds.
template <int K>
__attribute__((target("avx2"))) void convolve_bytes_avx2(const Elem* padded, int w, int h, Elem lo,
                                                         const std::int8_t* coef, std::uint8_t* bytes, Elem* out) {
  constexpr int kPairs = (K + 1) / 2;
  const int pw = w + K - 1, ph = h + K - 1;
  bytes_above(padded, pw * ph, lo, bytes);
  __m256i taps[K][kPairs];
  int group_end[K];  // rows [start, group_end[start]) are summed in 16 bits
  std::int32_t coef_sum = 0;
  for (int dy = 0; dy < K; ++dy)
    for (int j = 0; j < kPairs; ++j) {
      const int dx = 2 * j;
      const std::uint8_t c0 = static_cast<std::uint8_t>(coef[dy * K + dx]);
      const std::uint8_t c1 = dx + 1 < K ? static_cast<std::uint8_t>(coef[dy * K + dx + 1]) : 0;
      taps[dy][j] = _mm256_set1_epi16(static_cast<short>(c0 | c1 << 8));
    }
  for (int start = 0; start < K;) {
    int end = start, bound = 0;
    for (; end < K; ++end) {
      const int row = mask_row_bound<K>(coef, end);
      if (end > start && bound + row > 32767) break;
      bound += row;
    }
    group_end[start] = end;
    start = end;
  }
  for (int i = 0; i < K * K; ++i) coef_sum += coef[i];
  const __m256i bias = _mm256_set1_epi32(lo * coef_sum + 8), zero = _mm256_setzero_si256();
  const int blocked = w / 32 * 32;
  for (int y = 0; y < h; ++y) {
    Elem* o = out + y * w;
    for (int x = 0; x < blocked; x += 32) {
      __m256i acc[4] = {bias, bias, bias, bias};  // pixels 0-7, 8-15, 16-23, 24-31
      for (int start = 0; start < K; start = group_end[start]) {
        __m256i sum_lo = zero, sum_hi = zero;  // pixels 0-7 and 16-23; 8-15 and 24-31 (the unpacks' lanes)
        for (int dy = start; dy < group_end[start]; ++dy) {
          const std::uint8_t* r = bytes + (y + dy) * pw + x;
          for (int j = 0; j < kPairs; ++j) {
            const int dx = 2 * j;
            const __m256i a = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r + dx));
            const __m256i b = dx + 1 < K ? _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r + dx + 1)) : zero;
            sum_lo = _mm256_add_epi16(sum_lo, _mm256_maddubs_epi16(_mm256_unpacklo_epi8(a, b), taps[dy][j]));
            sum_hi = _mm256_add_epi16(sum_hi, _mm256_maddubs_epi16(_mm256_unpackhi_epi8(a, b), taps[dy][j]));
          }
        }
        acc[0] = _mm256_add_epi32(acc[0], _mm256_cvtepi16_epi32(_mm256_castsi256_si128(sum_lo)));
        acc[1] = _mm256_add_epi32(acc[1], _mm256_cvtepi16_epi32(_mm256_castsi256_si128(sum_hi)));
        acc[2] = _mm256_add_epi32(acc[2], _mm256_cvtepi16_epi32(_mm256_extracti128_si256(sum_lo, 1)));
        acc[3] = _mm256_add_epi32(acc[3], _mm256_cvtepi16_epi32(_mm256_extracti128_si256(sum_hi, 1)));
      }
      // floor(S / 16 + 1/2), saturated to 16 bits, in pixel order.
      for (int half = 0; half < 2; ++half) {
        const __m256i packed = _mm256_packs_epi32(_mm256_srai_epi32(acc[2 * half], kMaskCoefShift),
                                                  _mm256_srai_epi32(acc[2 * half + 1], kMaskCoefShift));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(o + x + 16 * half), _mm256_permute4x64_epi64(packed, 0xD8));
      }
    }
    convolve_columns<K>(padded, w, y, blocked, coef, o);
  }
}

// Whether every pair and every mask row keeps convolve_bytes_avx2's 16-bit sums exact.
template <int K>
bool mask_fits_bytes(const std::int8_t* coef) {
  for (int dy = 0; dy < K; ++dy)
    if (mask_row_bound<K>(coef, dy) > 32767) return false;
  return true;
}

#endif

template <int K>
KOREVO_INLINE void convolve_k(const Elem* src, const Elem* padded, int w, int h, const std::int8_t* coef, Elem* out,
                              FilterScratch& s) {
  (void)src;  // picks the host's byte route only
#if defined(KOREVO_AVX2_DISPATCH)
  // 3x3 is no faster by bytes: the scan and the conversion eat its gain.
  if (K > 3 && w >= 32 && has_avx2() && mask_fits_bytes<K>(coef)) {
    const auto [lo, hi] = value_range(src, w * h);  // the padding repeats src's values
    if (int{hi} - int{lo} <= 255) {
      convolve_bytes_avx2<K>(padded, w, h, lo, coef, s.bytes, out);
      return;
    }
  }
  if (w >= 16 && has_avx2()) {
    convolve_pairs_avx2<K>(padded, w, h, coef, out);
    return;
  }
#endif
  if constexpr (kVectorUnit)
    convolve_vector<K>(padded, w, h, coef, out, s.sum32);
  else
    convolve_scalar<K>(padded, w, h, coef, out);
}

// MEDIAN without a vector unit, 5x5 and 7x7, on an input spanning at most
// 256 values (camera images, THRESH outputs, most filters of them): Huang's
// sliding histogram, about a tenth of the network's instructions on the
// XScale. Each output row starts from its first window; each step right
// removes the leaving column's K values and adds the entering column's. Two
// levels, coarse bins of kFine fine ones: the coarse bin that holds the
// median is tracked from the last pixel (with the count of values below it,
// kept as values come and go), the fine bin found by a scan of fixed length.
// The time depends on the data only through the coarse steps: none on most
// pixels of a smooth image, up to 31 where a THRESH output's median jumps
// from 0 to 255.
// The counts live in the scratch, not on the stack, so that the XScale
// addresses them from one register.
template <int K>
KOREVO_INLINE void median_histogram(const Elem* padded, int w, int h, Elem lo, Elem* out, std::uint8_t* bytes,
                                    std::uint8_t* counts) {
  constexpr int kFine = kMedianFineBins, kShift = 3;
  static_assert(1 << kShift == kFine);
  constexpr int half = K * K / 2;  // the median is the value with `half` values below it
  const int pw = w + K - 1, ph = h + K - 1;
  bytes_above(padded, pw * ph, lo, bytes);
  std::uint8_t* const fine = counts;
  std::uint8_t* const coarse = counts + kMedianHistogramSpan;
  for (int y = 0; y < h; ++y) {
    std::fill(counts, counts + kMedianCounts, std::uint8_t{0});
    const std::uint8_t* top = bytes + y * pw;
    for (int dy = 0; dy < K; ++dy)
      for (int dx = 0; dx < K; ++dx) {
        const int b = top[dy * pw + dx];
        ++fine[b];
        ++coarse[b >> kShift];
      }
    int cb = 0, below = 0;  // below: the values in coarse bins under cb
    Elem* o = out + y * w;
    for (int x = 0;;) {
      while (below + coarse[cb] <= half) below += coarse[cb++];
      while (below > half) below -= coarse[--cb];
      const std::uint8_t* f = fine + cb * kFine;
      int t = below, steps = 0;
#pragma GCC unroll 8
      for (int j = 0; j < kFine; ++j) {
        t += f[j];
        steps += t <= half;
      }
      o[x] = static_cast<Elem>(lo + cb * kFine + steps);
      if (++x == w) break;
      const std::uint8_t* leave = top + x - 1;
      const std::uint8_t* enter = top + x + K - 1;
      const int cb_first = cb * kFine;  // a value is below bin cb when it is below cb_first
#pragma GCC unroll 7
      for (int dy = 0; dy < K; ++dy) {
        const int a = leave[dy * pw], b = enter[dy * pw];
        --fine[a];
        --coarse[a >> kShift];
        below -= a < cb_first;
        ++fine[b];
        ++coarse[b >> kShift];
        below += b < cb_first;
      }
    }
  }
}

#if defined(KOREVO_AVX2_DISPATCH)
// Lanes split by parity: a shuffle within each 128-bit half puts its even
// lanes in its low quadword, then the quadwords are reordered.
__attribute__((always_inline, target("avx2"))) inline __m256i split_halves(__m256i v, __m256i by_parity) {
  return _mm256_permute4x64_epi64(_mm256_shuffle_epi8(v, by_parity), 0xd8);
}
// What unpacklo and unpackhi of two vectors give (their 128-bit halves
// alternating), back in lane order.
__attribute__((always_inline, target("avx2"))) inline void in_order(__m256i lo, __m256i hi, __m256i& first,
                                                                    __m256i& second) {
  first = _mm256_permute2x128_si256(lo, hi, 0x20);
  second = _mm256_permute2x128_si256(lo, hi, 0x31);
}

// The lanes of the vector networks: 16-bit for any input, 8-bit (32 pixels a
// step) for an input less its minimum when it spans at most 256 values.
struct Lanes16 {
  using T = Elem;
  static constexpr int kLanes = 16;
  __attribute__((always_inline, target("avx2"))) static inline __m256i min(__m256i a, __m256i b) {
    return _mm256_min_epi16(a, b);
  }
  __attribute__((always_inline, target("avx2"))) static inline __m256i max(__m256i a, __m256i b) {
    return _mm256_max_epi16(a, b);
  }
  // Even lanes to the low 128 bits, odd lanes to the high 128 (in order).
  __attribute__((always_inline, target("avx2"))) static inline __m256i deinterleave(__m256i v) {
    return split_halves(v, _mm256_setr_epi8(0, 1, 4, 5, 8, 9, 12, 13, 2, 3, 6, 7, 10, 11, 14, 15,  //
                                            0, 1, 4, 5, 8, 9, 12, 13, 2, 3, 6, 7, 10, 11, 14, 15));
  }
  // Lanes of e and o alternating, e first: the low n in `first`, the rest in `second`.
  __attribute__((always_inline, target("avx2"))) static inline void interleave(__m256i e, __m256i o, __m256i& first,
                                                                               __m256i& second) {
    in_order(_mm256_unpacklo_epi16(e, o), _mm256_unpackhi_epi16(e, o), first, second);
  }
};
struct Lanes8 {
  using T = std::uint8_t;
  static constexpr int kLanes = 32;
  __attribute__((always_inline, target("avx2"))) static inline __m256i min(__m256i a, __m256i b) {
    return _mm256_min_epu8(a, b);
  }
  __attribute__((always_inline, target("avx2"))) static inline __m256i max(__m256i a, __m256i b) {
    return _mm256_max_epu8(a, b);
  }
  __attribute__((always_inline, target("avx2"))) static inline __m256i deinterleave(__m256i v) {
    return split_halves(v, _mm256_setr_epi8(0, 2, 4, 6, 8, 10, 12, 14, 1, 3, 5, 7, 9, 11, 13, 15,  //
                                            0, 2, 4, 6, 8, 10, 12, 14, 1, 3, 5, 7, 9, 11, 13, 15));
  }
  __attribute__((always_inline, target("avx2"))) static inline void interleave(__m256i e, __m256i o, __m256i& first,
                                                                               __m256i& second) {
    in_order(_mm256_unpacklo_epi8(e, o), _mm256_unpackhi_epi8(e, o), first, second);
  }
};

// NetworkCode a vector of pixels at a time: lane j of slot i holds what
// pixel x + j puts in slot i. Its own copy of the steps, because intrinsics
// inline only into functions compiled for AVX2.
template <const auto& Net, typename L>
struct NetworkCodeAvx2 {
  template <int I>
  __attribute__((always_inline, target("avx2"))) static inline void step(__m256i* v) {
    constexpr median_net::Step s = Net.steps[I];
    if constexpr (s.kind == median_net::Kind::MinOnly) {
      v[s.a] = L::min(v[s.a], v[s.b]);
    } else if constexpr (s.kind == median_net::Kind::MaxOnly) {
      v[s.b] = L::max(v[s.a], v[s.b]);
    } else {
      const __m256i lo = L::min(v[s.a], v[s.b]);
      v[s.b] = L::max(v[s.a], v[s.b]);
      v[s.a] = lo;
    }
  }
  template <int Start, std::size_t... I>
  __attribute__((always_inline, target("avx2"))) static inline void chunk(__m256i* v, std::index_sequence<I...>) {
    (step<Start + static_cast<int>(I)>(v), ...);
  }
  template <int Start = 0>
  __attribute__((always_inline, target("avx2"))) static inline void run(__m256i* v) {
    constexpr int n = Net.count - Start < 128 ? Net.count - Start : 128;
    chunk<Start>(v, std::make_index_sequence<n>{});
    if constexpr (Start + n < Net.count) run<Start + n>(v);
  }
};

template <typename T>
__attribute__((always_inline, target("avx2"))) inline __m256i load256(const T* p) {
  return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
}

// Two neighbouring K x K windows, at x = 2i and 2i + 1, share the K - 1
// columns 2i + 1 .. 2i + K - 1. Of those S = K (K - 1) values, sorted s_0 ..
// s_{S-1}, the median m (rank (K^2 - 1) / 2 of a window's K^2) lies at or
// above s_{m-K} and at or below s_m whichever K values the window adds (more
// than K^2 / 2 values would otherwise lie on one side of it), so dropping
// the m - K values below s_{m-K} and as many above s_m leaves it the median
// of the K + 1 ranks s_{m-K} .. s_m and the window's own column: 2K + 1
// values in two sorted runs. The shared ranks cost 340 min/max operations
// for 7x7 (88 for 5x5), each window's merge 14 (10): 184 a pixel against
// the merge network's 372 (54 against 152).
template <int K>
struct MedianPairs {
  static constexpr int kShared = K * (K - 1);
  static constexpr int kMedian = (K * K - 1) / 2;
  static constexpr int kFirst = kMedian - K;  // s_{m-K}; K + 1 ranks up to s_m
  static constexpr auto shared = median_net::build_columns_ranks<K - 1, K, kFirst, kMedian>();
  static constexpr auto finish = median_net::build_runs_median<K + 1, K>();
};

// Median<K>::run with both networks a vector of pixels a step: the column
// sort across columns, then for 3x3 the merge across output pixels and for
// 5x5 and 7x7 the merge of pairs of windows (MedianPairs), lane j of a
// vector holding the pair at 2 (i + j) and 2 (i + j) + 1: the sorted columns
// are stored once more split by the parity of their x, so that the pairs'
// columns load as whole vectors. The scalar networks finish each row's last
// columns. `put` stores a vector of medians, `put_one` a single one.
template <int K, typename L, typename Put, typename PutOne>
__attribute__((always_inline, target("avx2"))) inline void median_avx2_rows(const typename L::T* padded, int w, int h,
                                                                            typename L::T* columns, Put put,
                                                                            PutOne put_one) {
  using M = Median<K>;
  using T = typename L::T;
  constexpr int n = L::kLanes;
  const int pw = w + K - 1, hw = (pw + 1) / 2;
  // The scratch holds K padded rows, then both halves: (2K + 1) rows at most.
  static_assert(2 * K + 1 <= kMaxHeight + 2 * kMaxFilterPad, "the split columns fit the filter scratch");
  T* const even = columns + K * pw;  // column 2i's rank r at even[r * hw + i]
  T* const odd = even + K * hw;      // column 2i + 1's at odd[r * hw + i]
  for (int y = 0; y < h; ++y) {
    int x = 0;
    for (; x + n <= pw; x += n) {
      __m256i c[K];
      for (int r = 0; r < K; ++r) c[r] = load256(padded + (y + r) * pw + x);
      NetworkCodeAvx2<M::column_sort, L>::run(c);
      for (int r = 0; r < K; ++r)
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(columns + r * pw + x), c[M::column_sort.rank_slot[r]]);
    }
    for (; x < pw; ++x) M::sort_column(padded, pw, y, x, columns);
    x = 0;
    if constexpr (K >= 5) {
      using P = MedianPairs<K>;
      for (int r = 0; r < K; ++r) {
        int c = 0;
        for (; c + n <= pw; c += n) {  // c even
          const __m256i split = L::deinterleave(load256(columns + r * pw + c));
          _mm_storeu_si128(reinterpret_cast<__m128i*>(even + r * hw + c / 2), _mm256_castsi256_si128(split));
          _mm_storeu_si128(reinterpret_cast<__m128i*>(odd + r * hw + c / 2), _mm256_extracti128_si256(split, 1));
        }
        for (; c < pw; c += 2) {
          even[r * hw + c / 2] = columns[r * pw + c];
          if (c + 1 < pw) odd[r * hw + c / 2] = columns[r * pw + c + 1];
        }
      }
      for (; x + 2 * n <= w; x += 2 * n) {
        const int i = x / 2;
        __m256i v[P::kShared];
        for (int c = 1; c < K; ++c) {  // column 2i + c
          const T* src = c % 2 ? odd + i + (c - 1) / 2 : even + i + c / 2;
          for (int r = 0; r < K; ++r) v[(c - 1) * K + r] = load256(src + r * hw);
        }
        NetworkCodeAvx2<P::shared, L>::run(v);
        __m256i left[2 * K + 1], right[2 * K + 1];
        for (int j = 0; j <= K; ++j) left[j] = right[j] = v[P::shared.rank_slot[P::kFirst + j]];
        for (int r = 0; r < K; ++r) {
          left[K + 1 + r] = load256(even + r * hw + i);          // column 2i
          right[K + 1 + r] = load256(odd + r * hw + i + K / 2);  // column 2i + K (K odd)
        }
        NetworkCodeAvx2<P::finish, L>::run(left);
        NetworkCodeAvx2<P::finish, L>::run(right);
        __m256i first, second;
        L::interleave(left[P::finish.out], right[P::finish.out], first, second);
        put(y * w + x, first);
        put(y * w + x + n, second);
      }
    }
    for (; x + n <= w; x += n) {
      __m256i v[K * K];
      for (int c = 0; c < K; ++c)
        for (int r = 0; r < K; ++r) v[c * K + r] = load256(columns + r * pw + x + c);
      NetworkCodeAvx2<M::merge, L>::run(v);
      put(y * w + x, v[M::merge.out]);
    }
    for (; x < w; ++x) put_one(y * w + x, M::merge_columns(columns, pw, x));
  }
}

// Any input, 16-bit lanes.
template <int K>
__attribute__((target("avx2"))) void median_avx2(const Elem* padded, int w, int h, Elem* out, Elem* columns) {
  median_avx2_rows<K, Lanes16>(
      padded, w, h, columns,
      [out](int i, __m256i m) __attribute__((always_inline, target("avx2"))) {
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i), m);
      },
      [out](int i, Elem m) { out[i] = m; });
}

// An input spanning at most 256 values, as bytes above its minimum lo: twice
// the pixels a step. `bytes` holds the padded input, `columns` K padded rows.
template <int K>
__attribute__((target("avx2"))) void median_avx2_narrow(const Elem* padded, int w, int h, Elem lo, Elem* out,
                                                        std::uint8_t* bytes, std::uint8_t* columns) {
  const int pw = w + K - 1, ph = h + K - 1;
  bytes_above(padded, pw * ph, lo, bytes);
  const __m256i base = _mm256_set1_epi16(lo);
  median_avx2_rows<K, Lanes8>(
      bytes, w, h, columns, [ out, base ](int i, __m256i m) __attribute__((always_inline, target("avx2"))) {
        const __m256i first = _mm256_cvtepu8_epi16(_mm256_castsi256_si128(m));
        const __m256i second = _mm256_cvtepu8_epi16(_mm256_extracti128_si256(m, 1));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i), _mm256_add_epi16(first, base));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i + 16), _mm256_add_epi16(second, base));
      },
      [out, lo](int i, std::uint8_t m) { out[i] = static_cast<Elem>(lo + m); });
}

// The bits of the largest r with r (r - 1) < u: r < 2^b exactly when
// u <= 4^b - 2^b. With L = bit_width(u), b = ceil(L / 2) or one more.
constexpr int root_bits(std::uint32_t u) {
  const int b = (std::bit_width(u) + 1) / 2;
  return b + (((std::uint64_t{1} << (2 * b)) - (std::uint64_t{1} << b)) < u ? 1 : 0);
}
static_assert(root_bits(0) == 0 && root_bits(2) == 1 && root_bits(3) == 2 && root_bits(12) == 2 && root_bits(13) == 3 &&
              root_bits(65280) == 8 && root_bits(65281) == 9);

// One bit of the 16-bit root search: the bit stays set where
// (r | bit) (r | bit - 1) < u.
__attribute__((always_inline, target("avx2"))) inline __m256i root_step16(__m256i r, __m256i u, int bit) {
  const __m256i b = _mm256_set1_epi16(static_cast<short>(1 << bit));
  const __m256i c = _mm256_or_si256(r, b);
  const __m256i p = _mm256_mullo_epi16(c, _mm256_sub_epi16(c, _mm256_set1_epi16(1)));  // < 2^16
  const __m256i fails = _mm256_cmpeq_epi16(_mm256_subs_epu16(u, p), _mm256_setzero_si256());
  return _mm256_sub_epi16(c, _mm256_and_si256(fails, b));  // p >= u: the bit stays 0
}

// The largest unsigned 16-bit lane of a and b.
__attribute__((always_inline, target("avx2"))) inline std::uint32_t max_epu16(__m256i a, __m256i b) {
  const __m256i m = _mm256_max_epu16(a, b);
  const __m128i half = _mm_max_epu16(_mm256_castsi256_si128(m), _mm256_extracti128_si256(m, 1));
  const __m128i low = _mm_minpos_epu16(_mm_xor_si128(half, _mm_set1_epi16(-1)));  // the complement's least
  return 0xFFFFu ^ static_cast<std::uint32_t>(_mm_cvtsi128_si32(low) & 0xFFFF);
}

// The largest unsigned 32-bit lane of four vectors.
__attribute__((always_inline, target("avx2"))) inline std::uint32_t max_epu32(const __m256i* v) {
  const __m256i m = _mm256_max_epu32(_mm256_max_epu32(v[0], v[1]), _mm256_max_epu32(v[2], v[3]));
  __m128i h = _mm_max_epu32(_mm256_castsi256_si128(m), _mm256_extracti128_si256(m, 1));
  h = _mm_max_epu32(h, _mm_shuffle_epi32(h, 0x4e));
  h = _mm_max_epu32(h, _mm_shuffle_epi32(h, 0xb1));
  return static_cast<std::uint32_t>(_mm_cvtsi128_si32(h));
}

// column_sums_down in 16 columns a step: the row's change a - b in 16 bits
// (|a|, |b| < 32768 / n), a^2 - b^2 = (a - b)(a + b) by a 16 x 16 multiply-add
// against a zero high half; the columns past the last whole step as before.
template <int K>
__attribute__((always_inline, target("avx2"))) inline void column_sums_down_avx2(const Elem* padded, int pw, int y,
                                                                                 std::int32_t* vs1,
                                                                                 std::uint32_t* vs2) {
  const Elem* in = padded + (y + K - 1) * pw;
  const Elem* gone = padded + (y - 1) * pw;
  int x = 0;
  for (; x + 16 <= pw; x += 16) {
    const __m256i a = load256(in + x), b = load256(gone + x);
    const __m256i d = _mm256_sub_epi16(a, b), s = _mm256_add_epi16(a, b);
    const __m128i halves_d[2] = {_mm256_castsi256_si128(d), _mm256_extracti128_si256(d, 1)};
    const __m128i halves_s[2] = {_mm256_castsi256_si128(s), _mm256_extracti128_si256(s, 1)};
    for (int half = 0; half < 2; ++half) {
      const __m256i d32 = _mm256_cvtepi16_epi32(halves_d[half]);
      const __m256i square_change = _mm256_madd_epi16(d32, _mm256_cvtepu16_epi32(halves_s[half]));
      std::int32_t* p1 = vs1 + x + 8 * half;
      std::uint32_t* p2 = vs2 + x + 8 * half;
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(p1), _mm256_add_epi32(load256(p1), d32));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(p2), _mm256_add_epi32(load256(p2), square_change));
    }
  }
  for (; x < pw; ++x) {
    const std::int32_t a = in[x], b = gone[x];
    vs1[x] += a - b;
    vs2[x] += static_cast<std::uint32_t>(a * a) - static_cast<std::uint32_t>(b * b);
  }
}

// Whether the K padded rows under 32 output pixels (32 + K - 1 columns from
// p) hold a single value: about half of the late programs' STDV steps, on
// flat floors and flat stretches of filtered images. Row by row, so that
// the rest leave at their first row.
template <int K>
__attribute__((always_inline, target("avx2"))) inline bool uniform_block(const Elem* p, int pw) {
  const __m256i v = _mm256_set1_epi16(p[0]), all = _mm256_set1_epi8(-1);
  for (int d = 0; d < K; ++d) {
    const Elem* row = p + d * pw;
    const __m256i same = _mm256_and_si256(
        _mm256_and_si256(_mm256_cmpeq_epi16(load256(row), v), _mm256_cmpeq_epi16(load256(row + 16), v)),
        _mm256_cmpeq_epi16(load256(row + K - 1 + 16), v));
    if (!_mm256_testc_si256(same, all)) return false;
  }
  return true;
}

// The host's narrow STDV (every |element| <= largest < 32768 / n), the same
// integers as stdv_rows_running, 32 pixels a step. With X = n S2 - S1^2 =
// n^2 var (below 2^30 here), the rounded deviation r = (isqrt(q) + 1) / 2,
// q = floor(4X / n^2), is the largest r with (2r - 1)^2 <= q, that is with
// r (r - 1) < U = ceil(q / 4) = floor((X + floor(3 n^2 / 4)) / n^2), found
// bit by bit; r <= largest. Where every U of a step of 32 pixels is at most
// 65280 (r < 2^8: always for inputs within +-255, camera images and most
// filters of them), the root takes 16-bit lanes, 16 pixels a vector;
// otherwise 32-bit lanes and as many bits as largest has. (gcc's vectorised
// stdv_rows_running took 9 or 16 steps of isqrt(q) in 32-bit lanes, most of
// the kernel's time.) Each step takes only the bits its largest U needs
// (root_bits): flat floors, THRESH outputs away from their edges and
// noise-sized deviations need few of the eight; a step over a single value
// (uniform_block) none of the work. The division by n^2 is an exact multiply.
template <int K>
__attribute__((target("avx2"))) void stdv_avx2_narrow(const Elem* padded, int w, int h, int largest, Elem* out,
                                                      std::int32_t* vs1, std::uint32_t* vs2) {
  constexpr std::uint32_t n = K * K;
  // floor(x / n^2) = x m >> (32 + s) for every x < 2^31 (here x = X +
  // floor(3 n^2 / 4) < 2^30 + 2^22): m = ceil(2^(32+s) / n^2) < 2^32 with
  // 2^s <= n^2, and its excess e = m n^2 - 2^(32+s) holds x e < 2^(32+s).
  constexpr std::uint64_t d = std::uint64_t{n} * n;
  constexpr int s = [] {
    int b = 0;
    while ((std::uint64_t{2} << b) <= d) ++b;
    return b;
  }();
  constexpr std::uint64_t m = ((std::uint64_t{1} << (32 + s)) + d - 1) / d;
  static_assert(m < (std::uint64_t{1} << 32));
  static_assert((m * d - (std::uint64_t{1} << (32 + s))) << 31 <= (std::uint64_t{1} << (32 + s)));
  static_assert(32767ull * 32767 + 3 * d / 4 < (std::uint64_t{1} << 31));  // X <= (n largest)^2 <= 32767^2
  constexpr int kStep = 32;
  const __m256i magic = _mm256_set1_epi32(static_cast<int>(static_cast<std::uint32_t>(m)));
  const __m256i nn = _mm256_set1_epi32(static_cast<int>(n));
  const __m256i three_quarters = _mm256_set1_epi32(static_cast<int>(3 * d / 4));
  // U for the eight pixels from s1p's first.
  auto bound = [&](const std::int32_t* s1p, const std::uint32_t* s2p) __attribute__((always_inline, target("avx2"))) {
    __m256i s1 = _mm256_setzero_si256(), s2 = _mm256_setzero_si256();
    for (int k = 0; k < K; ++k) {
      s1 = _mm256_add_epi32(s1, load256(s1p + k));
      s2 = _mm256_add_epi32(s2, load256(s2p + k));
    }
    const __m256i x =
        _mm256_add_epi32(_mm256_sub_epi32(_mm256_mullo_epi32(nn, s2), _mm256_mullo_epi32(s1, s1)), three_quarters);
    const __m256i even = _mm256_srli_epi64(_mm256_mul_epu32(x, magic), 32 + s);
    const __m256i odd = _mm256_srli_epi64(_mm256_mul_epu32(_mm256_srli_epi64(x, 32), magic), s);
    return _mm256_blend_epi32(even, odd, 0xaa);  // odd's high halves
  };
  const bool byte_range = largest <= 255;
  int bits = 0;
  while ((1 << bits) <= largest) ++bits;
  const int pw = w + K - 1;
  column_sums_first<K>(padded, pw, vs1, vs2);
  for (int y = 0; y < h; ++y) {
    if (y > 0) column_sums_down_avx2<K>(padded, pw, y, vs1, vs2);
    Elem* o = out + y * w;
    for (int x0 = 0; x0 < w; x0 += kStep) {
      const int x = std::min(x0, w - kStep);            // the last step overlaps the one before: the same values again
      if (uniform_block<K>(padded + y * pw + x, pw)) {  // every window here deviates by 0
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(o + x), _mm256_setzero_si256());
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(o + x + 16), _mm256_setzero_si256());
        continue;
      }
      __m256i u[4];
#pragma GCC unroll 4
      for (int v = 0; v < 4; ++v) u[v] = bound(vs1 + x + 8 * v, vs2 + x + 8 * v);
      __m256i r[2];
      // Wider inputs whose 32 windows here all have U <= 65280 (r < 2^8)
      // take the 16-bit steps too: smooth stretches of scaled images.
      const std::uint32_t top = byte_range ? 0 : max_epu32(u);
      if (top <= 65280) {
        __m256i u16[2];
#pragma GCC unroll 2
        for (int v = 0; v < 2; ++v) {  // 16-bit lanes in pixel order (the pack interleaves 128-bit halves)
          u16[v] = _mm256_permute4x64_epi64(_mm256_packus_epi32(u[2 * v], u[2 * v + 1]), 0xd8);
          r[v] = _mm256_setzero_si256();
        }
        // Straight-line code from the first bit this step needs (U <= 65025: at most 8).
#define KOREVO_ROOT_STEP(b)                \
  case (b) + 1:                            \
    r[0] = root_step16(r[0], u16[0], (b)); \
    r[1] = root_step16(r[1], u16[1], (b)); \
    [[fallthrough]];
        switch (root_bits(byte_range ? max_epu16(u16[0], u16[1]) : top)) {
          KOREVO_ROOT_STEP(7)
          KOREVO_ROOT_STEP(6)
          KOREVO_ROOT_STEP(5)
          KOREVO_ROOT_STEP(4)
          KOREVO_ROOT_STEP(3)
          KOREVO_ROOT_STEP(2)
          KOREVO_ROOT_STEP(1)
          KOREVO_ROOT_STEP(0)
          default:
            break;
        }
#undef KOREVO_ROOT_STEP
      } else {
        __m256i r32[4];
        for (int v = 0; v < 4; ++v) r32[v] = _mm256_setzero_si256();
        for (int b = std::min(bits, root_bits(top)) - 1; b >= 0; --b) {
          const __m256i bit = _mm256_set1_epi32(1 << b);
#pragma GCC unroll 4
          for (int v = 0; v < 4; ++v) {
            const __m256i c = _mm256_or_si256(r32[v], bit);
            const __m256i p = _mm256_mullo_epi32(c, _mm256_sub_epi32(c, _mm256_set1_epi32(1)));  // < 2^24
            const __m256i passes = _mm256_cmpgt_epi32(u[v], p);
            r32[v] = _mm256_sub_epi32(c, _mm256_andnot_si256(passes, bit));
          }
        }
#pragma GCC unroll 2
        for (int v = 0; v < 2; ++v)
          r[v] = _mm256_permute4x64_epi64(_mm256_packs_epi32(r32[2 * v], r32[2 * v + 1]), 0xd8);
      }
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(o + x), r[0]);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(o + x + 16), r[1]);
    }
  }
}

// Whether every one of n >= 16 elements is lo or hi (a THRESH output, a
// mask, a constant), 64 at a time, so that a camera image is turned down at
// once.
__attribute__((target("avx2"))) bool two_valued(const Elem* src, int n, Elem lo, Elem hi) {
  const __m256i los = _mm256_set1_epi16(lo), his = _mm256_set1_epi16(hi);
  auto either = [&](int i) __attribute__((always_inline, target("avx2"))) {
    const __m256i v = load256(src + i);
    return _mm256_or_si256(_mm256_cmpeq_epi16(v, los), _mm256_cmpeq_epi16(v, his));
  };
  const __m256i all = _mm256_set1_epi8(-1);
  int i = 0;
  for (; i + 64 <= n; i += 64) {
    const __m256i e =
        _mm256_and_si256(_mm256_and_si256(either(i), either(i + 16)), _mm256_and_si256(either(i + 32), either(i + 48)));
    if (!_mm256_testc_si256(e, all)) return false;
  }
  for (; i < n; i += 16)  // the last 16, overlapping what came before
    if (!_mm256_testc_si256(either(std::min(i, n - 16)), all)) return false;
  return true;
}

// STDV of an input holding only lo and hi (two_valued), 32 pixels a step:
// with k of a window's n elements at hi, X = n S2 - S1^2 = k (n - k)
// (hi - lo)^2, so the output is one of n + 1 values, the same integers as
// stdv_rows gives for that X, taken from a table by k. k comes from the
// padded input's indicator of hi, summed down K rows and along K columns in
// bytes (k <= 49). The robot keeps its general kernel (and its charge): this
// is a host route for the THRESH outputs late programs feed STDV.
template <int K>
__attribute__((target("avx2"))) void stdv_avx2_two_valued(const Elem* padded, int w, int h, Elem lo, Elem hi, Elem* out,
                                                          std::uint8_t* indicator, std::uint8_t* column_counts) {
  constexpr int n = K * K;
  constexpr int kTables = (n + 1 + 15) / 16;  // 16 entries a byte shuffle
  alignas(32) std::uint8_t low_bytes[kTables][32] = {}, high_bytes[kTables][32] = {};
  const std::uint64_t span = static_cast<std::uint64_t>(std::int64_t{hi} - lo);
  for (int k = 0; k <= n; ++k) {
    const std::uint64_t q = 4 * (static_cast<std::uint64_t>(k * (n - k)) * span * span) / (n * n);
    std::uint64_t root = 0;  // isqrt(q): q <= 4 * 600 * 65535^2 / n^2 < 2^44
    for (int bit = 21; bit >= 0; --bit) {
      const std::uint64_t candidate = root | (std::uint64_t{1} << bit);
      if (candidate * candidate <= q) root = candidate;
    }
    const auto r = static_cast<std::uint16_t>(std::min<std::uint64_t>((root + 1) / 2, kElemMax));
    for (int lane = 0; lane < 2; ++lane) {  // a byte shuffle looks up within each 128-bit half
      low_bytes[k / 16][16 * lane + k % 16] = static_cast<std::uint8_t>(r & 0xFF);
      high_bytes[k / 16][16 * lane + k % 16] = static_cast<std::uint8_t>(r >> 8);
    }
  }
  const int pw = w + K - 1, ph = h + K - 1;
  const __m256i his = _mm256_set1_epi16(hi), ones = _mm256_set1_epi8(1);
  for (int i0 = 0; i0 < pw * ph; i0 += 32) {  // the indicator, 1 where hi
    const int i = std::min(i0, pw * ph - 32);
    const __m256i a = _mm256_cmpeq_epi16(load256(padded + i), his);
    const __m256i b = _mm256_cmpeq_epi16(load256(padded + i + 16), his);
    const __m256i bytes = _mm256_permute4x64_epi64(_mm256_packs_epi16(a, b), 0xd8);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(indicator + i), _mm256_and_si256(bytes, ones));
  }
  for (int y = 0; y < h; ++y) {
    for (int x0 = 0; x0 < pw; x0 += 32) {  // each column's count over the K rows
      const int x = std::min(x0, pw - 32);
      __m256i c = load256(indicator + y * pw + x);
      for (int d = 1; d < K; ++d) c = _mm256_add_epi8(c, load256(indicator + (y + d) * pw + x));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(column_counts + x), c);
    }
    Elem* o = out + y * w;
    for (int x0 = 0; x0 < w; x0 += 32) {
      const int x = std::min(x0, w - 32);
      __m256i k = load256(column_counts + x);
      for (int d = 1; d < K; ++d) k = _mm256_add_epi8(k, load256(column_counts + x + d));
      // Bytes 0-7, 16-23, 8-15, 24-31, so that the unpacks below give pixels in order.
      k = _mm256_permute4x64_epi64(k, 0xd8);
      const __m256i index = _mm256_and_si256(k, _mm256_set1_epi8(15));
      __m256i low = _mm256_setzero_si256(), high = _mm256_setzero_si256();
      for (int t = 0; t < kTables; ++t) {
        const __m256i in_table = _mm256_cmpeq_epi8(_mm256_srli_epi16(_mm256_andnot_si256(index, k), 4),
                                                   _mm256_set1_epi8(static_cast<char>(t)));
        low = _mm256_or_si256(low, _mm256_and_si256(in_table, _mm256_shuffle_epi8(load256(low_bytes[t]), index)));
        high = _mm256_or_si256(high, _mm256_and_si256(in_table, _mm256_shuffle_epi8(load256(high_bytes[t]), index)));
      }
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(o + x), _mm256_unpacklo_epi8(low, high));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(o + x + 16), _mm256_unpackhi_epi8(low, high));
    }
  }
}
#endif

template <int K>
KOREVO_INLINE void median_network(const Elem* padded, int w, int h, Elem* out, Elem* columns) {
#if defined(KOREVO_AVX2_DISPATCH)
  if (w >= 16 && has_avx2()) {
    median_avx2<K>(padded, w, h, out, columns);
    return;
  }
#endif
  Median<K>::run(padded, w, h, out, columns);
}

template <int K>
KOREVO_INLINE FilterRoute median_k(const Elem* src, int w, int h, Elem* out, FilterScratch& s) {
  if constexpr (K == 3) {  // one kernel for every input
    median_network<K>(s.padded, w, h, out, s.tmp16);
    return FilterRoute::Narrow;
  } else {
    const auto [lo, hi] = value_range(src, w * h);
    const bool narrow = int{hi} - int{lo} < kMedianHistogramSpan;
    if constexpr (!kVectorUnit) {
      if (narrow) {
        median_histogram<K>(s.padded, w, h, lo, out, s.bytes, s.counts);
        return FilterRoute::Narrow;
      }
    }
#if defined(KOREVO_AVX2_DISPATCH)
    if (narrow && w >= 32 && has_avx2()) {
      // tmp16 as bytes: K padded rows and their halves by parity, well within it
      median_avx2_narrow<K>(s.padded, w, h, lo, out, s.bytes, reinterpret_cast<std::uint8_t*>(s.tmp16));
      return FilterRoute::Narrow;
    }
#endif
    median_network<K>(s.padded, w, h, out, s.tmp16);
    return narrow ? FilterRoute::Narrow : FilterRoute::Wide;
  }
}

template <int K>
KOREVO_INLINE FilterRoute stdv(const Elem* src, int w, int h, Elem* out, FilterScratch& s) {
  const Elem* padded = s.padded;
  std::int32_t* vs1 = s.sum32;
  std::uint64_t* vs2_wide = s.sum64;
  std::uint32_t* vs2_narrow = s.sum32b;
  const auto [lo, hi] = value_range(src, w * h);  // the padding repeats src's values: its extremes are src's
  const int largest = std::max<int>(hi, -lo);
  const FilterRoute route = largest >= 32768 / (K * K) ? FilterRoute::Wide : FilterRoute::Narrow;
#if defined(KOREVO_AVX2_DISPATCH)
  if (w >= 32 && has_avx2() && two_valued(src, w * h, lo, hi)) {
    stdv_avx2_two_valued<K>(padded, w, h, lo, hi, out, s.bytes, reinterpret_cast<std::uint8_t*>(s.sum32));
    return route;
  }
#endif
  if (route == FilterRoute::Wide) {  // 64 bits on every target
    if constexpr (kVectorUnit)
      stdv_rows<K>(padded, w, h, out, vs1, vs2_wide);
    else
      stdv_rows_wide_nodiv<K>(padded, w, h, out, vs1, vs2_wide);
    return FilterRoute::Wide;
  }
#if defined(__x86_64__)
#if defined(KOREVO_AVX2_DISPATCH)
  if (w >= 32 && has_avx2()) {
    stdv_avx2_narrow<K>(padded, w, h, largest, out, vs1, vs2_narrow);
    return FilterRoute::Narrow;
  }
#endif
  if (largest <= 255)
    stdv_rows_running<K, 9>(padded, w, h, out, vs1, vs2_narrow);
  else
    stdv_rows_running<K, 16>(padded, w, h, out, vs1, vs2_narrow);
#else
  stdv_rows_sliding<K>(padded, w, h, out, vs1, vs2_narrow);
#endif
  return FilterRoute::Narrow;
}

template <int K>
KOREVO_INLINE FilterRoute filter_k(Filter f, const Elem* src, int w, int h, Elem* out, FilterScratch& s) {
  pad_replicate(src, w, h, K / 2, s.padded);
  switch (f) {
    case Filter::Max:
      max_min<K, true>(s.padded, w, h, out, s.tmp16);
      break;
    case Filter::Min:
      max_min<K, false>(s.padded, w, h, out, s.tmp16);
      break;
    case Filter::Mean:
      mean<K>(s.padded, w, h, out, s.sum32);
      break;
    case Filter::Median:
      return median_k<K>(src, w, h, out, s);
    case Filter::Stdv:
      return stdv<K>(src, w, h, out, s);
  }
  return FilterRoute::Narrow;
}

// Nearest integer of p / 65536, ties away from zero (the robot's route;
// the host's multiplies split it in 32-bit halves).
[[maybe_unused]] KOREVO_INLINE std::int64_t round_q16(std::int64_t p) {
  return p >= 0 ? (p + 32768) >> 16 : -((32768 - p) >> 16);
}

// Saturating 16-bit add and subtract computed in 16 bits (wrap, then detect
// the overflow from the signs), which vectorises to twice as many lanes as the
// widening form. Equal to sat_elem(a + b) and sat_elem(a - b); a core without
// a vector unit (the XScale) is faster with those, so the choice is the
// target's (same results, tested on both; kVectorUnit above).
KOREVO_INLINE Elem sat_add16(Elem a, Elem b) {
  const std::uint16_t ua = static_cast<std::uint16_t>(a), ub = static_cast<std::uint16_t>(b);
  const std::uint16_t r = static_cast<std::uint16_t>(ua + ub);
  const std::uint16_t overflow = static_cast<std::uint16_t>(~(ua ^ ub) & (ua ^ r));
  const std::uint16_t saturated = static_cast<std::uint16_t>((ua >> 15) + 0x7FFF);
  return static_cast<Elem>(static_cast<std::int16_t>(overflow) < 0 ? saturated : r);
}
KOREVO_INLINE Elem sat_sub16(Elem a, Elem b) {
  const std::uint16_t ua = static_cast<std::uint16_t>(a), ub = static_cast<std::uint16_t>(b);
  const std::uint16_t r = static_cast<std::uint16_t>(ua - ub);
  const std::uint16_t overflow = static_cast<std::uint16_t>((ua ^ ub) & (ua ^ r));
  const std::uint16_t saturated = static_cast<std::uint16_t>((ua >> 15) + 0x7FFF);
  return static_cast<Elem>(static_cast<std::int16_t>(overflow) < 0 ? saturated : r);
}

// Saturating product from its low and high 16-bit halves (what vector units
// multiply natively): in range exactly when the high half is the low half's
// sign extension. Equal to sat_elem(a * b).
KOREVO_INLINE Elem sat_mul16(Elem a, Elem b) {
  const std::int32_t p = std::int32_t{a} * b;
  const auto lo = static_cast<std::int16_t>(p);
  const auto hi = static_cast<std::int16_t>(p >> 16);
  const auto saturated = static_cast<std::int16_t>((hi >> 15) ^ 0x7FFF);
  return hi == static_cast<std::int16_t>(lo >> 15) ? lo : saturated;
}

KOREVO_INLINE Elem div_elem(std::int32_t a, std::int32_t b) {
  if (b == 0) return 1;
  return sat_elem(static_cast<std::int32_t>(div_round(a, b)));
}

// div_elem without a division, for the XScale (no divide instruction; the
// 64-bit one is a library call of about 80 instructions): floor(x / d) for
// divisors up to 1024 from an exact reciprocal in a 4 KB table, x * m >> 32
// with m = floor(2^32 / d) + 1, exact while x * d < 2^32 (here x <= 2^15,
// d <= 2^10); beyond, the quotient is under 32 and five restoring steps
// find it. The remainder then rounds it, ties away from zero. For d = 1 the
// table holds 2^32 - 1, which gives x - 1 with remainder 1, and the rounding
// adds the 1 back. Camera-like divisors take the table; the profile is
// estimated on them.
inline constexpr std::uint32_t kReciprocalDivisors = 1024;
struct ReciprocalTable {
  std::uint32_t m[kReciprocalDivisors + 1];
};
constexpr ReciprocalTable make_reciprocals() {
  ReciprocalTable t{};
  t.m[1] = 0xFFFFFFFFu;
  for (std::uint32_t d = 2; d <= kReciprocalDivisors; ++d)
    t.m[d] = static_cast<std::uint32_t>((std::uint64_t{1} << 32) / d + 1);
  return t;
}
constexpr ReciprocalTable kReciprocals = make_reciprocals();

// The quotient comes back in 32 bits (within Elem's range): returned as an
// Elem, the XScale build sign-extended it before each 16-bit store, two
// instructions of 32 a pixel. (Unused on a host built without the AVX2
// clones, whose portable route divides.)
[[maybe_unused]] KOREVO_INLINE std::int32_t div_elem_by_reciprocal(std::int32_t a, std::int32_t b) {
  // b = 0 goes through (m[0] = 0: q = 0, r = x) and the rounding makes q = 1,
  // kept positive: the protected division's 1, without a branch.
  const std::int32_t sa = a >> 31, sb = b >> 31;  // -1 where negative
  const std::uint32_t x = static_cast<std::uint32_t>((a ^ sa) - sa), d = static_cast<std::uint32_t>((b ^ sb) - sb);
  std::uint32_t q, r;
  if (d <= kReciprocalDivisors) {
    q = static_cast<std::uint32_t>((std::uint64_t{x} * kReciprocals.m[d]) >> 32);
    r = x - q * d;
  } else {
    q = 0;
    r = x;
    for (int k = 4; k >= 0; --k) {
      const std::uint32_t t = d << k;
      if (r >= t) {
        r -= t;
        q |= 1u << k;
      }
    }
  }
  q += 2 * r >= d;
  const std::int32_t sign = b == 0 ? 0 : sa ^ sb;
  const std::int32_t v = (static_cast<std::int32_t>(q) ^ sign) - sign;  // in [-32768, 32768]
  return std::min(v, std::int32_t{kElemMax});
}

#if defined(KOREVO_AVX2_DISPATCH)
// True when every lane's quotient x / d (16-bit unsigned lanes) is below
// 2^k, that is when (x >> k) < d everywhere.
__attribute__((always_inline, target("avx2"))) inline bool quotients_below(__m256i x, __m256i d, int k) {
  const __m256i shifted = _mm256_srl_epi16(x, _mm_cvtsi32_si128(k));
  const __m256i at_least = _mm256_cmpeq_epi16(_mm256_subs_epu16(d, shifted), _mm256_setzero_si256());
  return _mm256_testz_si256(at_least, at_least);
}

// div_elem_by_reciprocal for eight elements: the reciprocals by a gather,
// x * m >> 32 by two 32 x 32 -> 64 multiplies (even and odd lanes), the five
// restoring steps where some lane's divisor is past the table, each lane
// keeping the route its divisor takes. Its time does not depend on the
// quotients: divide_avx2 takes it for blocks whose quotients need more than
// 8 restoring steps.
__attribute__((always_inline, target("avx2"))) inline void divide8_by_reciprocal(const Elem* a, const Elem* b,
                                                                                 Elem* out) {
  const __m256i last = _mm256_set1_epi32(kReciprocalDivisors), one = _mm256_set1_epi32(1);
  const __m256i zero = _mm256_setzero_si256(), all = _mm256_set1_epi32(-1), max = _mm256_set1_epi32(kElemMax);
  const auto* table = reinterpret_cast<const int*>(kReciprocals.m);
  const __m256i av = _mm256_cvtepi16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(a)));
  const __m256i bv = _mm256_cvtepi16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(b)));
  const __m256i x = _mm256_abs_epi32(av), d = _mm256_abs_epi32(bv);
  const __m256i in_table = _mm256_cmpgt_epi32(_mm256_add_epi32(last, one), d);
  const __m256i m = _mm256_i32gather_epi32(table, _mm256_min_epi32(d, last), 4);
  const __m256i even = _mm256_srli_epi64(_mm256_mul_epu32(x, m), 32);
  const __m256i odd = _mm256_mul_epu32(_mm256_srli_epi64(x, 32), _mm256_srli_epi64(m, 32));
  const __m256i q_table = _mm256_blend_epi32(even, odd, 0xAA);
  const __m256i r_table = _mm256_sub_epi32(x, _mm256_mullo_epi32(q_table, d));
  __m256i q = q_table, r = r_table;
  if (_mm256_movemask_epi8(in_table) != -1) {  // some divisor past the table
    __m256i rs = x, qs = zero;
    for (int k = 4; k >= 0; --k) {
      const __m256i t = _mm256_slli_epi32(d, k);
      const __m256i take = _mm256_xor_si256(_mm256_cmpgt_epi32(t, rs), all);  // rs >= t
      rs = _mm256_sub_epi32(rs, _mm256_and_si256(t, take));
      qs = _mm256_or_si256(qs, _mm256_and_si256(_mm256_set1_epi32(1 << k), take));
    }
    q = _mm256_blendv_epi8(qs, q_table, in_table);
    r = _mm256_blendv_epi8(rs, r_table, in_table);
  }
  q = _mm256_sub_epi32(q, _mm256_xor_si256(_mm256_cmpgt_epi32(d, _mm256_add_epi32(r, r)), all));  // 2r >= d
  const __m256i sign = _mm256_xor_si256(_mm256_srai_epi32(av, 31), _mm256_srai_epi32(bv, 31));
  __m256i v = _mm256_min_epi32(_mm256_sub_epi32(_mm256_xor_si256(q, sign), sign), max);
  v = _mm256_blendv_epi8(v, one, _mm256_cmpeq_epi32(bv, zero));
  const __m128i packed = _mm_packs_epi32(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out), packed);
}

// div_elem sixteen elements at a time by restoring division in 16-bit
// lanes: magnitudes x <= 32768 and d, then for each quotient bit k from the
// highest the block needs, r >= d << k takes it (tested as (r >> k) >= d,
// so d << k never matters where it overflows). Quotients of camera-like
// images are small: a block takes 2, 4 or 8 steps, the fewest its largest
// quotient allows; one that needs more takes the reciprocal table instead
// (16 steps cost twice the table's time). A zero divisor divides as 65535
// and gives 1 at the end; the scalar route finishes the tail. Exhaustively
// equal to div_elem over every int16 pair
// (tests/core/test_kernels_reference.cpp).
__attribute__((target("avx2"))) void divide_avx2(const Elem* a, const Elem* b, int n, Elem* out) {
  const __m256i zero = _mm256_setzero_si256();
  const __m256i one = _mm256_set1_epi16(1), max = _mm256_set1_epi16(kElemMax);
  int i = 0;
  for (; i + 16 <= n; i += 16) {
    const __m256i av = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(a + i));
    const __m256i bv = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b + i));
    const __m256i by_zero = _mm256_cmpeq_epi16(bv, zero);
    const __m256i x = _mm256_abs_epi16(av);  // -32768 gives 0x8000: 32768 unsigned
    const __m256i d = _mm256_or_si256(_mm256_abs_epi16(bv), by_zero);
    if (!quotients_below(x, d, 8)) {
      divide8_by_reciprocal(a + i, b + i, out + i);
      divide8_by_reciprocal(a + i + 8, b + i + 8, out + i + 8);
      continue;
    }
    const int steps = quotients_below(x, d, 2) ? 2 : quotients_below(x, d, 4) ? 4 : 8;
    __m256i q = zero, r = x;
    for (int k = steps - 1; k >= 0; --k) {
      const __m128i count = _mm_cvtsi32_si128(k);
      const __m256i take = _mm256_cmpeq_epi16(_mm256_subs_epu16(d, _mm256_srl_epi16(r, count)), zero);
      r = _mm256_sub_epi16(r, _mm256_and_si256(_mm256_sll_epi16(d, count), take));
      q = _mm256_or_si256(q, _mm256_and_si256(_mm256_sll_epi16(one, count), take));
    }
    // Round half away from zero: r < d <= 32768, so 2r fits; 2r >= d adds one.
    const __m256i up = _mm256_cmpeq_epi16(_mm256_subs_epu16(d, _mm256_add_epi16(r, r)), zero);
    q = _mm256_sub_epi16(q, up);  // q <= 32768
    const __m256i negative = _mm256_srai_epi16(_mm256_xor_si256(av, bv), 15);
    const __m256i positive = _mm256_min_epu16(q, max);                              // 32768 saturates
    __m256i v = _mm256_blendv_epi8(positive, _mm256_sub_epi16(zero, q), negative);  // -32768 as 0x8000
    v = _mm256_blendv_epi8(v, one, by_zero);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i), v);
  }
  for (; i < n; ++i) out[i] = static_cast<Elem>(div_elem_by_reciprocal(a[i], b[i]));
}
#endif

}  // namespace

KOREVO_VECTOR_CLONES FilterRoute filter(Filter f, const Elem* src, int w, int h, int side, Elem* out,
                                        FilterScratch& s) {
  switch (side) {
    case 3:
      return filter_k<3>(f, src, w, h, out, s);
    case 5:
      return filter_k<5>(f, src, w, h, out, s);
    default:
      return filter_k<7>(f, src, w, h, out, s);
  }
}

KOREVO_VECTOR_CLONES void convolve(const Elem* src, int w, int h, const std::int8_t* coef, int side, Elem* out,
                                   FilterScratch& s) {
  pad_replicate(src, w, h, side / 2, s.padded);
  switch (side) {
    case 3:
      convolve_k<3>(src, s.padded, w, h, coef, out, s);
      break;
    case 5:
      convolve_k<5>(src, s.padded, w, h, coef, out, s);
      break;
    default:
      convolve_k<7>(src, s.padded, w, h, coef, out, s);
      break;
  }
}

KOREVO_VECTOR_CLONES void threshold(const Elem* src, int n, Fixed t, Elem* out) {
  // For an integer m, m > t exactly when m > floor(t).
  const std::int32_t ft = t >> kFracBits;
  if (ft >= kElemMax) {
    std::fill(out, out + n, Elem{0});
    return;
  }
  if (ft < kElemMin) {
    std::fill(out, out + n, Elem{255});
    return;
  }
  const Elem limit = static_cast<Elem>(ft);  // comparing in 16 bits vectorises well
  for (int i = 0; i < n; ++i) out[i] = src[i] > limit ? Elem{255} : Elem{0};
}

KOREVO_VECTOR_CLONES void arith_mm(Arith op, const Elem* a, const Elem* b, int n, Elem* out) {
  switch (op) {
    case Arith::Add:
      if constexpr (kVectorUnit)
        for (int i = 0; i < n; ++i) out[i] = sat_add16(a[i], b[i]);
      else
        for (int i = 0; i < n; ++i) out[i] = sat_elem(a[i] + b[i]);
      break;
    case Arith::Sub:
      if constexpr (kVectorUnit)
        for (int i = 0; i < n; ++i) out[i] = sat_sub16(a[i], b[i]);
      else
        for (int i = 0; i < n; ++i) out[i] = sat_elem(a[i] - b[i]);
      break;
    case Arith::Mul:
      if constexpr (kVectorUnit)
        for (int i = 0; i < n; ++i) out[i] = sat_mul16(a[i], b[i]);
      else
        for (int i = 0; i < n; ++i) out[i] = sat_elem(a[i] * b[i]);
      break;
    case Arith::Div:
#if defined(KOREVO_AVX2_DISPATCH)
      if (has_avx2()) {
        divide_avx2(a, b, n, out);
        break;
      }
#endif
      if constexpr (kVectorUnit)
        for (int i = 0; i < n; ++i) out[i] = div_elem(a[i], b[i]);
      else
        for (int i = 0; i < n; ++i) out[i] = static_cast<Elem>(div_elem_by_reciprocal(a[i], b[i]));
      break;
  }
}

namespace {
// out[i] = table[m[i]] for n elements all within 0..255, one at a time:
// gcc's vectorisation of the loop (lanes extracted and inserted one by one)
// and AVX2's gathers both ran slower than scalar loads on a Zen 2. (Only
// gcc builds the host's release; clang, the fuzz build's, may vectorise.)
#if defined(__GNUC__) && !defined(__clang__)
__attribute__((optimize("no-tree-vectorize")))
#endif
void look_up(const Elem* m, int n, const Elem* table, Elem* out) {
#pragma GCC unroll 8
  for (int i = 0; i < n; ++i) out[i] = table[static_cast<std::uint16_t>(m[i])];
}

// multiply_q16 for |s| < 1 (MUL by a fraction; DIV by any |s| > 1, as its
// reciprocal), s = +-b / 65536: q = (|m| b + 2^15) >> 16 from the 16 x 16
// product's halves, the high half plus the low half's top bit, in 16-bit
// lanes. q <= 32768 (|m| = 32768, b = 65535), so only a positive result
// saturates. gcc keeps the portable loop in 32-bit lanes, hence the AVX2
// route; both are tested against the definition on every int16 element.
[[maybe_unused]] KOREVO_INLINE Elem multiply_fraction_elem(Elem m, std::uint16_t b, bool s_negative) {
  const auto v = static_cast<std::uint16_t>(m);
  const auto v_sign = static_cast<std::uint16_t>(static_cast<std::int16_t>(v) >> 15);
  const auto a = static_cast<std::uint16_t>((v ^ v_sign) - v_sign);  // |m|, 32768 as 0x8000
  const std::uint32_t p = std::uint32_t{a} * b;
  const auto q = static_cast<std::uint16_t>((p >> 16) + ((p & 0xFFFFu) >> 15));
  const bool negative = (v_sign != 0) != s_negative;
  return static_cast<Elem>(negative ? static_cast<std::uint16_t>(0u - q) : std::min<std::uint16_t>(q, 32767));
}

#if defined(KOREVO_AVX2_DISPATCH)
__attribute__((target("avx2"))) void multiply_fraction_avx2(const Elem* m, std::uint16_t b, bool s_negative, int n,
                                                            Elem* out) {
  const __m256i bv = _mm256_set1_epi16(static_cast<short>(b));
  const __m256i s_sign = _mm256_set1_epi16(static_cast<short>(s_negative ? -1 : 0));
  const __m256i largest = _mm256_set1_epi16(32767);
  int i = 0;
  for (; i + 16 <= n; i += 16) {
    const __m256i v = load256(m + i);
    const __m256i v_sign = _mm256_srai_epi16(v, 15);
    const __m256i a = _mm256_sub_epi16(_mm256_xor_si256(v, v_sign), v_sign);
    const __m256i q = _mm256_add_epi16(_mm256_mulhi_epu16(a, bv), _mm256_srli_epi16(_mm256_mullo_epi16(a, bv), 15));
    const __m256i negative = _mm256_xor_si256(v_sign, s_sign);
    const __m256i positive = _mm256_min_epu16(q, largest);
    const __m256i result = _mm256_blendv_epi8(positive, _mm256_sub_epi16(_mm256_setzero_si256(), q), negative);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i), result);
  }
  for (; i < n; ++i) out[i] = multiply_fraction_elem(m[i], b, s_negative);
}
#endif

KOREVO_INLINE void multiply_fraction(const Elem* m, std::uint16_t b, bool s_negative, int n, Elem* out) {
#if defined(KOREVO_AVX2_DISPATCH)
  if (has_avx2()) {
    multiply_fraction_avx2(m, b, s_negative, n, out);
    return;
  }
#endif
  for (int i = 0; i < n; ++i) out[i] = multiply_fraction_elem(m[i], b, s_negative);
}

// sat(round_q16(m * s)) for each element: MUL by a scalar, and DIV by one
// as a multiply by its reciprocal.
KOREVO_INLINE void multiply_q16(const Elem* m, Fixed s, int n, Elem* out) {
  if constexpr (kVectorUnit) {
    // The host, in 32-bit lanes: with a = |m|, b = |s| = bh 2^16 + bl,
    // round_q16 is sign (a bh + (a bl + 2^15) >> 16), both terms below
    // 2^31, then saturated: the same integers as the 64-bit product.
    const std::uint32_t b = s < 0 ? 0u - static_cast<std::uint32_t>(s) : static_cast<std::uint32_t>(s);
    const std::uint32_t bh = b >> 16, bl = b & 0xFFFFu;
    if (bh == 0) {
      multiply_fraction(m, static_cast<std::uint16_t>(bl), s < 0, n, out);
      return;
    }
    for (int i = 0; i < n; ++i) {
      const std::int32_t v = m[i];
      const auto a = static_cast<std::uint32_t>(v < 0 ? -v : v);
      const std::uint32_t q = a * bh + ((a * bl + 32768u) >> 16);
      const bool negative = (v < 0) != (s < 0);
      out[i] = negative ? static_cast<Elem>(-static_cast<std::int32_t>(std::min<std::uint32_t>(q, 32768u)))
                        : static_cast<Elem>(std::min<std::uint32_t>(q, 32767u));
    }
  } else {
    for (int i = 0; i < n; ++i) out[i] = sat_elem64(round_q16(std::int64_t{m[i]} * s));
  }
}
}  // namespace

KOREVO_VECTOR_CLONES void arith_ms(Arith op, const Elem* m, Fixed s, bool scalar_first, int n, Elem* out) {
  switch (op) {
    case Arith::Add:
    case Arith::Sub: {
      // The scalar joins the matrix as the nearest integer (clamped: beyond
      // +-65536 every result saturates anyway).
      const std::int32_t si = std::clamp(fixed_round(s), -65536, 65536);
      if (kVectorUnit && si >= kElemMin && si <= kElemMax) {  // 16-bit saturating lanes, same results
        const auto e = static_cast<Elem>(si);
        if (op == Arith::Add)
          for (int i = 0; i < n; ++i) out[i] = sat_add16(m[i], e);
        else if (scalar_first)
          for (int i = 0; i < n; ++i) out[i] = sat_sub16(e, m[i]);
        else
          for (int i = 0; i < n; ++i) out[i] = sat_sub16(m[i], e);
      } else if (op == Arith::Add)
        for (int i = 0; i < n; ++i) out[i] = sat_elem(m[i] + si);
      else if (scalar_first)
        for (int i = 0; i < n; ++i) out[i] = sat_elem(si - m[i]);
      else
        for (int i = 0; i < n; ++i) out[i] = sat_elem(m[i] - si);
      break;
    }
    case Arith::Mul:
      multiply_q16(m, s, n, out);
      break;
    case Arith::Div:
      if (scalar_first) {  // s / m, element by element
        const auto quotient = [s](Elem v) {
          return v == 0 ? Elem{1} : sat_elem64(div_round(s, std::int64_t{v} * kOne));
        };
        if (kVectorUnit && n >= 1024) {
          // The host: a 64-bit division per element was a third of an
          // evolution's time. An image's elements lie in 0..255, so for a
          // whole matrix each of those is divided once, up front (the same
          // function: the same results), and the elements are looked up.
          // (Filling the table as values appeared, behind a check per
          // element, ran at half this speed on a Zen 2.) Short vectors
          // keep the plain loop; the robot keeps it too, as its profile
          // measured.
          std::array<Elem, 256> table;
          for (int v = 0; v < 256; ++v) table[static_cast<std::size_t>(v)] = quotient(static_cast<Elem>(v));
          const auto [lo, hi] = value_range(m, n);
          if (lo >= 0 && hi <= 255) {  // every element in the table: no test per element
            look_up(m, n, table.data(), out);
          } else {
            for (int i = 0; i < n; ++i) {
              const Elem v = m[i];
              out[i] = static_cast<std::uint16_t>(v) < 256 ? table[static_cast<std::uint16_t>(v)] : quotient(v);
            }
          }
        } else {
          for (int i = 0; i < n; ++i) out[i] = quotient(m[i]);
        }
      } else if (s > -kDivTiny && s < kDivTiny) {  // protected: a tiny divisor gives 1
        std::fill(out, out + n, Elem{1});
      } else {  // m / s as m * (1 / s): one division, then multiplies
        multiply_q16(m, fixed_div(kOne, s), n, out);
      }
      break;
  }
}

namespace {
// A row's weighted sum fits in 32 bits at the default image size, which keeps
// the XScale's inner loop free of 64-bit adds.
using RowSum =
    std::conditional_t < std::int64_t{kMaxWidth} * kMaxWidth* kElemMax<INT32_MAX, std::int32_t, std::int64_t>;
// Centre of gravity along one axis: weights max(m, 0); -1 at the first
// row/column, +1 at the last; 0 for an empty (all non-positive) matrix.
Fixed normalised_cog(std::int64_t weighted, std::int64_t total, int extent) {
  if (total == 0 || extent <= 1) return 0;
  const std::int64_t span = extent - 1;
  return sat_fixed(div_round((2 * weighted - span * total) * kOne, span * total));
}

#if defined(KOREVO_AVX2_DISPATCH)
// CoGH's sums, sixteen elements a step: max(v, 0) against the columns'
// indices and against ones by pmaddwd (pairs of products below
// 2 * 32767 * kMaxWidth), a row's lanes in 32 bits: taken only where RowSum
// is 32 bits (the default image size), as the loop below. The same integers
// as that loop, which GCC vectorises widened to 32 bits first, at 1.6 times
// this kernel's time. (CoGV's loop has no weights within a row: GCC's own is
// as fast.)
__attribute__((target("avx2"))) void cog_sums_avx2(const Elem* src, int w, int h, std::int64_t& total,
                                                   std::int64_t& by_column) {
  const __m256i zero = _mm256_setzero_si256(), ones = _mm256_set1_epi16(1), step = _mm256_set1_epi16(16);
  const __m256i first = _mm256_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  total = by_column = 0;
  for (int y = 0; y < h; ++y) {
    const Elem* row = src + static_cast<std::ptrdiff_t>(y) * w;
    __m256i sum = zero, weighted = zero, column = first;
    int x = 0;
    for (; x + 16 <= w; x += 16, column = _mm256_add_epi16(column, step)) {
      const __m256i v = _mm256_max_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(row + x)), zero);
      sum = _mm256_add_epi32(sum, _mm256_madd_epi16(v, ones));
      weighted = _mm256_add_epi32(weighted, _mm256_madd_epi16(v, column));
    }
    alignas(32) std::int32_t lanes[8], weights[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), sum);
    _mm256_store_si256(reinterpret_cast<__m256i*>(weights), weighted);
    RowSum row_total = 0, row_weighted = 0;
    for (int k = 0; k < 8; ++k) {
      row_total += lanes[k];
      row_weighted += weights[k];
    }
    for (; x < w; ++x) {
      const std::int32_t v = std::max<std::int32_t>(row[x], 0);
      row_total += v;
      row_weighted += v * x;
    }
    total += row_total;
    by_column += row_weighted;
  }
}
#endif
}  // namespace

KOREVO_VECTOR_CLONES Fixed center_of_gravity_h(const Elem* src, int w, int h) {
#if defined(KOREVO_AVX2_DISPATCH)
  if (std::is_same_v<RowSum, std::int32_t> && has_avx2()) {
    std::int64_t total, by_column;
    cog_sums_avx2(src, w, h, total, by_column);
    return normalised_cog(by_column, total, w);
  }
#endif
  std::int64_t total = 0, weighted = 0;
  for (int y = 0; y < h; ++y) {
    const Elem* row = src + y * w;
    RowSum row_total = 0, row_weighted = 0;
    for (int x = 0; x < w; ++x) {
      const std::int32_t v = std::max<std::int32_t>(row[x], 0);
      row_total += v;
      row_weighted += v * x;
    }
    total += row_total;
    weighted += row_weighted;
  }
  return normalised_cog(weighted, total, w);
}

KOREVO_VECTOR_CLONES Fixed center_of_gravity_v(const Elem* src, int w, int h) {
  std::int64_t total = 0, weighted = 0;
  for (int y = 0; y < h; ++y) {
    const Elem* row = src + y * w;
    std::int32_t row_total = 0;
    for (int x = 0; x < w; ++x) row_total += std::max<std::int32_t>(row[x], 0);
    total += row_total;
    weighted += std::int64_t{row_total} * y;
  }
  return normalised_cog(weighted, total, h);
}

KOREVO_VECTOR_CLONES Fixed matrix_mean(const Elem* src, int n) {
  // 32-bit partial sums (4096 elements cannot overflow them) vectorise.
  std::int64_t s = 0;
  for (int i = 0; i < n; i += 4096) {
    const int end = std::min(n, i + 4096);
    std::int32_t part = 0;
    for (int j = i; j < end; ++j) part += src[j];
    s += part;
  }
  return sat_fixed(div_round(s * kOne, n));
}

void copy_window(const Elem* src, int w, int x0, int y0, int cw, int ch, Elem* out) {
  for (int y = 0; y < ch; ++y) std::copy_n(src + (y0 + y) * w + x0, cw, out + y * cw);
}

}  // namespace korevo::kernels
