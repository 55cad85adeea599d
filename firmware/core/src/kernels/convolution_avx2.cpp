// CONV's AVX2 routes (x86-64; declared in avx2.hpp).
#include "avx2.hpp"

#if defined(KOREVO_AVX2_DISPATCH)
namespace korevo::kernels {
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

template void convolve_pairs_avx2<3>(const Elem*, int, int, const std::int8_t*, Elem*);
template void convolve_pairs_avx2<5>(const Elem*, int, int, const std::int8_t*, Elem*);
template void convolve_pairs_avx2<7>(const Elem*, int, int, const std::int8_t*, Elem*);
template void convolve_bytes_avx2<5>(const Elem*, int, int, Elem, const std::int8_t*, std::uint8_t*, Elem*);
template void convolve_bytes_avx2<7>(const Elem*, int, int, Elem, const std::int8_t*, std::uint8_t*, Elem*);
template bool mask_fits_bytes<5>(const std::int8_t*);
template bool mask_fits_bytes<7>(const std::int8_t*);

}  // namespace korevo::kernels
#endif
