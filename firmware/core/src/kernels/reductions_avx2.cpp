// CoGH's and MMEAN's sums by AVX2 (x86-64; declared in avx2.hpp).
#include "avx2.hpp"

#if defined(KOREVO_AVX2_DISPATCH)
namespace korevo::kernels {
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
    std::int32_t row_total = 0, row_weighted = 0;  // taken only where a row's sums fit 32 bits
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

// MMEAN's sum, sixteen elements a step by pmaddwd against ones (a lane
// gains at most 2 * 32768 a step, so its 32 bits take 2^15 steps: they are
// added into 64 bits every 2^14). GCC's own loop widens to 32 bits first, at
// about twice this kernel's time.
__attribute__((target("avx2"))) std::int64_t sum_avx2(const Elem* src, int n) {
  constexpr int kStepsPerFlush = 1 << 14;
  const __m256i ones = _mm256_set1_epi16(1);
  std::int64_t total = 0;
  int i = 0;
  while (i + 16 <= n) {
    __m256i sum = _mm256_setzero_si256();
    for (int k = 0; k < kStepsPerFlush && i + 16 <= n; ++k, i += 16)
      sum =
          _mm256_add_epi32(sum, _mm256_madd_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(src + i)), ones));
    alignas(32) std::int32_t lanes[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), sum);
    for (std::int32_t v : lanes) total += v;
  }
  for (; i < n; ++i) total += src[i];
  return total;
}

}  // namespace korevo::kernels
#endif
