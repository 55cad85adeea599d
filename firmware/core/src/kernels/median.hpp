#pragma once
// MEDIAN's portable routes: sorting networks run as straight-line min/max
// code, and the robot's sliding histogram.
#include "common.hpp"

namespace korevo::kernels {
namespace {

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

}  // namespace
}  // namespace korevo::kernels
