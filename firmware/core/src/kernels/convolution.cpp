// CONV: the portable routes and kernels::convolve, which takes the host's
// AVX2 routes where they apply.
#include "avx2.hpp"
#include "common.hpp"

namespace korevo::kernels {
namespace {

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

}  // namespace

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

}  // namespace korevo::kernels
