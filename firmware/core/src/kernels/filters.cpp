// The window filters MAX, MIN, MEAN, MEDIAN and STDV behind one entry,
// kernels::filter, which pads the input and takes each filter's route.
#include "avx2.hpp"
#include "common.hpp"
#include "median.hpp"
#include "stdv.hpp"

namespace korevo::kernels {
namespace {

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

}  // namespace korevo::kernels
