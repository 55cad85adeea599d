// The reductions of a matrix to a scalar (CoGH, CoGV, MMEAN) and EXTRACT's
// window copy.
#include "avx2.hpp"
#include "common.hpp"

namespace korevo::kernels {
namespace {
// A row's weighted sum fits in 32 bits at the default image size, which keeps
// the XScale's inner loop free of 64-bit adds.
using RowSum =
    std::conditional_t<(std::int64_t{kMaxWidth} * kMaxWidth * kElemMax < INT32_MAX), std::int32_t, std::int64_t>;
// Centre of gravity along one axis: weights max(m, 0); -1 at the first
// row/column, +1 at the last; 0 for an empty (all non-positive) matrix.
KOREVO_INLINE Fixed normalised_cog(std::int64_t weighted, std::int64_t total, int extent) {
  if (total == 0 || extent <= 1) return 0;
  const std::int64_t span = extent - 1;
  return sat_fixed(div_round((2 * weighted - span * total) * kOne, span * total));
}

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
#if defined(KOREVO_AVX2_DISPATCH)
  if (has_avx2()) return sat_fixed(div_round(sum_avx2(src, n) * kOne, n));
#endif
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