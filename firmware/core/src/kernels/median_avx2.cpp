// MEDIAN's AVX2 routes (x86-64; declared in avx2.hpp).
#include "avx2.hpp"
#include "median.hpp"

#if defined(KOREVO_AVX2_DISPATCH)
namespace korevo::kernels {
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

template void median_avx2<3>(const Elem*, int, int, Elem*, Elem*);
template void median_avx2<5>(const Elem*, int, int, Elem*, Elem*);
template void median_avx2<7>(const Elem*, int, int, Elem*, Elem*);
template void median_avx2_narrow<5>(const Elem*, int, int, Elem, Elem*, std::uint8_t*, std::uint8_t*);
template void median_avx2_narrow<7>(const Elem*, int, int, Elem, Elem*, std::uint8_t*, std::uint8_t*);

}  // namespace korevo::kernels
#endif
