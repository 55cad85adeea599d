#pragma once
// STDV's portable routes: the definition's (stdv_rows), the robot's narrow
// and wide kernels, and the host's portable narrow kernel.
#include "common.hpp"

namespace korevo::kernels {
namespace {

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

}  // namespace
}  // namespace korevo::kernels
