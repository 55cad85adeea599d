#pragma once
// The image kernels behind the matrix primitives. Plain functions over
// contiguous int16 matrices, integer only, writing into caller-owned memory:
// the interpreter calls them with its own scratch, the benchmarks directly.
// Filters use replicated borders and keep the input's size.
#include <cstdint>

#include "korevo/core/fixed.hpp"
#include "korevo/core/limits.hpp"

namespace korevo::kernels {

inline constexpr int kPaddedRow = kMaxWidth + 2 * kMaxFilterPad;
inline constexpr int kPaddedPixels = kPaddedRow * (kMaxHeight + 2 * kMaxFilterPad);
// MEDIAN's histogram: 256 fine bins, then coarse bins of kMedianFineBins.
inline constexpr int kMedianHistogramSpan = 256;
inline constexpr int kMedianFineBins = 8;
inline constexpr int kMedianCounts = kMedianHistogramSpan + kMedianHistogramSpan / kMedianFineBins;

// Scratch memory for the filters, sized once for the largest image and mask:
// the padded copy and a separable pass's output span the image, the running
// sums one padded row.
struct FilterScratch {
  Elem padded[kPaddedPixels];
  Elem tmp16[kPaddedPixels];
  std::int32_t sum32[kPaddedRow];
  std::uint32_t sum32b[kPaddedRow];
  std::uint64_t sum64[kPaddedRow];
  std::uint8_t bytes[kPaddedPixels];   // MEDIAN's histogram route: the padded input less its minimum
  std::uint8_t counts[kMedianCounts];  // and its counts, fine then coarse
};

enum class Filter : std::uint8_t { Max, Min, Mean, Median, Stdv };

// Which kernel the robot runs for a filter where that changes its time
// (cost_profile.hpp's wide entries): MEDIAN 5x5 or 7x7 of an input whose
// values span more than 256 (max - min > 255) runs a sorting network
// instead of a histogram; STDV of an input with some |element| >= 32768 / n
// (n = side^2) runs in 64 bits instead of 32. Those are Wide; everything
// else is Narrow. filter() says which on every target, whatever kernel it
// ran itself, so that the desktop charges what the robot runs.
enum class FilterRoute : std::uint8_t { Narrow, Wide };

// MAX / MIN / MEAN / MEDIAN / STDV over a side x side window (3, 5 or 7).
FilterRoute filter(Filter f, const Elem* src, int w, int h, int side, Elem* out, FilterScratch& s);
// CONV: out = round(sum(coef * pixel) / 16), coef row-major side x side.
void convolve(const Elem* src, int w, int h, const std::int8_t* coef, int side, Elem* out, FilterScratch& s);
// THRESH: 255 where the element exceeds t, else 0 (cv::threshold THRESH_BINARY).
void threshold(const Elem* src, int n, Fixed t, Elem* out);

enum class Arith : std::uint8_t { Add, Sub, Mul, Div };
// Element-wise a (op) b on two matrices of the same size.
void arith_mm(Arith op, const Elem* a, const Elem* b, int n, Elem* out);
// Element-wise m (op) s, or s (op) m when scalar_first.
void arith_ms(Arith op, const Elem* m, Fixed s, bool scalar_first, int n, Elem* out);

// Reductions to a scalar (Q16.16).
Fixed center_of_gravity_h(const Elem* src, int w, int h);
Fixed center_of_gravity_v(const Elem* src, int w, int h);
Fixed matrix_mean(const Elem* src, int n);

// Copies the window (x0, y0, cw, ch) of a w-wide matrix to a contiguous out.
void copy_window(const Elem* src, int w, int x0, int y0, int cw, int ch, Elem* out);

// Window side (3, 5 or 7) from a scalar: floor(3 |s|) mod 3 picks 3, 5, 7.
constexpr int mask_side_from_scalar(Fixed s) {
  const std::uint64_t thirds = (std::uint64_t{fixed_abs(s)} * 3) >> kFracBits;
  return 3 + 2 * static_cast<int>(thirds % 3);
}

}  // namespace korevo::kernels
