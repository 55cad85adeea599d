// STDV's AVX2 routes (x86-64; declared in avx2.hpp).
#include "avx2.hpp"
#include "stdv.hpp"

#if defined(KOREVO_AVX2_DISPATCH)
namespace korevo::kernels {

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

template void stdv_avx2_narrow<3>(const Elem*, int, int, int, Elem*, std::int32_t*, std::uint32_t*);
template void stdv_avx2_narrow<5>(const Elem*, int, int, int, Elem*, std::int32_t*, std::uint32_t*);
template void stdv_avx2_narrow<7>(const Elem*, int, int, int, Elem*, std::int32_t*, std::uint32_t*);
template void stdv_avx2_two_valued<3>(const Elem*, int, int, Elem, Elem, Elem*, std::uint8_t*, std::uint8_t*);
template void stdv_avx2_two_valued<5>(const Elem*, int, int, Elem, Elem, Elem*, std::uint8_t*, std::uint8_t*);
template void stdv_avx2_two_valued<7>(const Elem*, int, int, Elem, Elem, Elem*, std::uint8_t*, std::uint8_t*);

}  // namespace korevo::kernels
#endif
