// The image kernels against plain brute-force definitions (replicated
// borders, exact integer rounding) over the whole int16 range and odd sizes:
// the window filters, CONV and the median networks. Needs nothing beyond the
// standard library, so it runs on the XScale build too.
#include <gtest/gtest.h>

#include "kernel_definitions.hpp"

namespace korevo {
namespace {

TEST(KernelsReference, FiltersMatchTheirDefinitions) {
  auto scratch = std::make_unique<kernels::FilterScratch>();
  TestRng rng(11);
  const kernels::Filter filters[] = {kernels::Filter::Max, kernels::Filter::Min, kernels::Filter::Mean,
                                     kernels::Filter::Median, kernels::Filter::Stdv};
  for (const Case& c : kCases) {
    const Matrix m = spanning(rng, c);
    std::vector<Elem> out(m.v.size());
    for (kernels::Filter f : filters)
      for (int k : {3, 5, 7}) {
        kernels::filter(f, m.v.data(), m.w, m.h, k, out.data(), *scratch);
        int bad = 0;
        for (int y = 0; y < m.h; ++y)
          for (int x = 0; x < m.w; ++x)
            if (out[y * m.w + x] != reference(f, m, x, y, k) && bad++ < 3)
              ADD_FAILURE() << "filter " << static_cast<int>(f) << " k=" << k << " " << m.w << "x" << m.h << " at ("
                            << x << "," << y << "): " << out[y * m.w + x] << " vs " << reference(f, m, x, y, k);
      }
  }
}

TEST(KernelsReference, MedianAndStdvReportTheRouteTheRobotRunsAndMedianIsExactOnBinaryImages) {
  auto scratch = std::make_unique<kernels::FilterScratch>();
  TestRng rng(13);
  for (const Case& c : kCases) {
    const Matrix m = spanning(rng, c);
    const kernels::FilterRoute wide_if_5_or_7 =
        c.hi - c.lo <= 255 ? kernels::FilterRoute::Narrow : kernels::FilterRoute::Wide;
    std::vector<Elem> out(m.v.size());
    for (int k : {3, 5, 7}) {
      EXPECT_EQ(kernels::filter(kernels::Filter::Median, m.v.data(), m.w, m.h, k, out.data(), *scratch),
                k == 3 ? kernels::FilterRoute::Narrow : wide_if_5_or_7)
          << m.w << "x" << m.h << " in [" << c.lo << ", " << c.hi << "]";
      const bool stdv_wide = std::max(c.hi, -c.lo) >= 32768 / (k * k);
      EXPECT_EQ(kernels::filter(kernels::Filter::Stdv, m.v.data(), m.w, m.h, k, out.data(), *scratch),
                stdv_wide ? kernels::FilterRoute::Wide : kernels::FilterRoute::Narrow)
          << m.w << "x" << m.h << " in [" << c.lo << ", " << c.hi << "]";
      EXPECT_EQ(kernels::filter(kernels::Filter::Mean, m.v.data(), m.w, m.h, k, out.data(), *scratch),
                kernels::FilterRoute::Narrow);
    }
  }
  for (int trial = 0; trial < 20; ++trial) {
    const Matrix m = binary_blobs(rng, rng.range(1, 60), rng.range(1, 40));
    std::vector<Elem> out(m.v.size());
    for (int k : {3, 5, 7}) {
      kernels::filter(kernels::Filter::Median, m.v.data(), m.w, m.h, k, out.data(), *scratch);
      for (int y = 0; y < m.h; ++y)
        for (int x = 0; x < m.w; ++x)
          ASSERT_EQ(out[y * m.w + x], reference(kernels::Filter::Median, m, x, y, k))
              << "k=" << k << " " << m.w << "x" << m.h << " at " << x << "," << y;
    }
  }
}

// The largest deviations of narrow inputs (windows of -A and A alternating,
// where the root needs all its bits: A = 255, the 16-bit steps' bound, and
// the narrow bound of each window) and the smallest (flat windows beside
// them), on widths either side of the host's 32-pixel steps.
TEST(KernelsReference, StdvIsExactAtTheLargestDeviationsOfNarrowInputs) {
  auto scratch = std::make_unique<kernels::FilterScratch>();
  for (int k : {3, 5, 7})
    for (int amplitude : {255, 32768 / (k * k) - 1})
      for (int w : {31, 32, 33, 64, 77}) {
        Matrix m{w, 9, std::vector<Elem>(static_cast<std::size_t>(w * 9))};
        for (int y = 0; y < m.h; ++y)
          for (int x = 0; x < m.w; ++x)
            m.v[static_cast<std::size_t>(y * w + x)] =
                static_cast<Elem>(x > w / 2 ? 17 : ((x + y) % 2 == 0 ? amplitude : -amplitude));
        std::vector<Elem> out(m.v.size());
        EXPECT_EQ(kernels::filter(kernels::Filter::Stdv, m.v.data(), m.w, m.h, k, out.data(), *scratch),
                  kernels::FilterRoute::Narrow);
        for (int y = 0; y < m.h; ++y)
          for (int x = 0; x < m.w; ++x)
            ASSERT_EQ(out[y * w + x], reference(kernels::Filter::Stdv, m, x, y, k))
                << "k=" << k << " " << w << "x" << m.h << " at " << x << "," << y << ", amplitude " << amplitude;
        // a checkerboard window deviates by amplitude (1 - 1/k^4)^(1/2)
        EXPECT_EQ(out[4 * w + 4], std::lround(amplitude * std::sqrt(1.0 - 1.0 / (k * k * k * k))))
            << "k=" << k << " " << w << ", amplitude " << amplitude;
      }
}

// The host's STDV takes in each step of 32 pixels only the root bits its
// largest deviation needs: blocks of two-valued noise whose amplitudes
// differ from block to block (and row to row) put each block's largest root
// on either side of every power of two, for the 16-bit and 32-bit steps.
TEST(KernelsReference, StdvIsExactWhereEachBlockOfPixelsTakesItsOwnRootSteps) {
  auto scratch = std::make_unique<kernels::FilterScratch>();
  TestRng rng(17);
  for (int k : {3, 5, 7})
    for (int largest : {255, 32768 / (k * k) - 1})
      for (int trial = 0; trial < 12; ++trial) {
        Matrix m{96 + trial, 10, std::vector<Elem>(static_cast<std::size_t>((96 + trial) * 10))};
        for (int y = 0; y < m.h; ++y)
          for (int block = 0; block * 32 < m.w; ++block) {
            const int amplitude = rng.range(0, 1 << rng.range(0, largest > 255 ? 12 : 9));
            const int low = rng.range(-largest, largest - std::min(amplitude, 2 * largest));
            for (int x = block * 32; x < std::min(m.w, block * 32 + 32); ++x)
              m.v[static_cast<std::size_t>(y * m.w + x)] =
                  static_cast<Elem>(std::clamp(low + (rng.range(0, 2) == 0 ? 0 : amplitude), -largest, largest));
          }
        m.v[0] = static_cast<Elem>(largest);  // the whole matrix's bound, for the lane width
        std::vector<Elem> out(m.v.size());
        EXPECT_EQ(kernels::filter(kernels::Filter::Stdv, m.v.data(), m.w, m.h, k, out.data(), *scratch),
                  kernels::FilterRoute::Narrow);
        for (int y = 0; y < m.h; ++y)
          for (int x = 0; x < m.w; ++x)
            ASSERT_EQ(out[y * m.w + x], reference(kernels::Filter::Stdv, m, x, y, k))
                << "k=" << k << " " << m.w << "x" << m.h << " at " << x << "," << y << ", bound " << largest;
      }
}

// The host's STDV of an input of two values (a THRESH output, a mask, a
// constant) reads each window's deviation from a table by its count of the
// larger value: every count of every side, pairs on both routes (the wide
// one from 32768 / n), widths on either side of the 32-pixel step, and the
// same inputs with one third value (the general kernels) for comparison.
TEST(KernelsReference, StdvOfTwoValuedInputsMatchesItsDefinition) {
  auto scratch = std::make_unique<kernels::FilterScratch>();
  TestRng rng(19);
  const std::pair<int, int> pairs[] = {{0, 255}, {0, 1}, {-7, -6}, {5, 5}, {100, 3639}, {-1309, 1309}, {-32768, 32767}};
  const std::pair<int, int> sizes[] = {{32, 3}, {33, 9}, {77, 5}, {96, 12}};
  for (int k : {3, 5, 7})
    for (const auto& [lo, hi] : pairs)
      for (const auto& [w, h] : sizes)
        for (bool third : {false, true}) {
          Matrix m{w, h, std::vector<Elem>(static_cast<std::size_t>(w * h))};
          const int percent = rng.range(5, 95);  // the share at hi: windows of every count
          for (Elem& e : m.v) e = static_cast<Elem>(rng.range(0, 99) < percent ? hi : lo);
          m.v[static_cast<std::size_t>(rng.range(0, w * h - 1))] = static_cast<Elem>(hi);
          if (third) m.v.back() = static_cast<Elem>(lo == hi ? lo - 1 : (lo + hi) / 2 == lo ? hi - 1 : (lo + hi) / 2);
          std::vector<Elem> out(m.v.size());
          const int largest = std::max({std::abs(lo), std::abs(hi), std::abs(int{m.v.back()})});
          EXPECT_EQ(kernels::filter(kernels::Filter::Stdv, m.v.data(), w, h, k, out.data(), *scratch),
                    largest >= 32768 / (k * k) ? kernels::FilterRoute::Wide : kernels::FilterRoute::Narrow)
              << "k=" << k << " values " << lo << ", " << hi;
          for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
              ASSERT_EQ(out[y * w + x], reference(kernels::Filter::Stdv, m, x, y, k))
                  << "k=" << k << " " << w << "x" << h << " at " << x << "," << y << ", values " << lo << ", " << hi
                  << (third ? " and one third" : "");
        }
}

// CONV of m against its definition; the count of saturated outputs.
int expect_convolution_matches(const Matrix& m, const std::int8_t* coef, int k, kernels::FilterScratch& scratch) {
  std::vector<Elem> out(m.v.size());
  kernels::convolve(m.v.data(), m.w, m.h, coef, k, out.data(), scratch);
  int saturated = 0;
  for (int y = 0; y < m.h; ++y)
    for (int x = 0; x < m.w; ++x) {
      const std::vector<std::int32_t> v = window(m, x, y, k);
      std::int64_t s = 0;
      for (int i = 0; i < k * k; ++i) s += std::int64_t{coef[i]} * v[i];
      const Elem want = sat_elem64(floor_div(s + 8, 16));
      saturated += want == 32767 || want == -32768;
      EXPECT_EQ(out[y * m.w + x], want) << "k=" << k << " " << m.w << "x" << m.h << " at " << x << "," << y;
      if (out[y * m.w + x] != want) return saturated;  // one report a case
    }
  return saturated;
}

TEST(KernelsReference, ConvolutionMatchesItsDefinition) {
  auto scratch = std::make_unique<kernels::FilterScratch>();
  TestRng rng(12);
  for (const Case& c : kCases)
    for (int k : {3, 5, 7}) {
      const Matrix m = test::random_matrix(rng, c.w, c.h, c.lo, c.hi);
      std::int8_t coef[49];
      for (int i = 0; i < k * k; ++i) coef[i] = static_cast<std::int8_t>(rng.range(-16, 16));
      expect_convolution_matches(m, coef, k, *scratch);
    }
}

// The extreme masks on extreme pixels: the sums that saturate, both ways,
// on every route (the host's 16-pixel blocks and their tails).
TEST(KernelsReference, ConvolutionSaturatesAtTheExtremeMasks) {
  auto scratch = std::make_unique<kernels::FilterScratch>();
  TestRng rng(13);
  for (int k : {3, 5, 7})
    for (int sign : {1, -1}) {
      Matrix m = test::random_matrix(rng, 37, 9, -32768, 32767);
      for (int x = 0; x < 20; ++x) m.v[static_cast<std::size_t>(x)] = sign > 0 ? 32767 : -32768;  // a saturated run
      std::int8_t coef[49];
      for (int i = 0; i < k * k; ++i) coef[i] = static_cast<std::int8_t>(i % 3 == 1 ? -16 * sign : 16 * sign);
      EXPECT_GT(expect_convolution_matches(m, coef, k, *scratch), 0) << "k=" << k << " sign " << sign << " saturates";
    }
}

// The host's byte route (inputs spanning at most 256 values, 32 pixels a
// step) at its bounds: the two ends of the span alternating, or its top
// nearly everywhere, under masks of +-16 (the largest pair and row sums its
// 16-bit lanes hold), sparse masks
// (rows summed together), spans placed low, around zero and at the top (the
// sums saturate there), at widths either side of its steps.
TEST(KernelsReference, ConvolutionIsExactOnNarrowInputsAtTheBounds) {
  auto scratch = std::make_unique<kernels::FilterScratch>();
  TestRng rng(14);
  for (int k : {3, 5, 7})
    for (int lo : {-32768, -128, 0, 32512})
      for (int w : {31, 32, 33, 64, 77})
        for (bool flat : {false, true}) {  // a checkerboard of the span's ends, or its top with one low pixel
          Matrix m{w, 9, std::vector<Elem>(static_cast<std::size_t>(w * 9))};
          for (int y = 0; y < m.h; ++y)
            for (int x = 0; x < m.w; ++x)
              m.v[static_cast<std::size_t>(y * w + x)] =
                  static_cast<Elem>(lo + (flat ? (x + y > 0 ? 255 : 0) : ((x + y) % 2 == 0 ? 255 : 0)));
          std::int8_t all[49], checker[49], sparse[49], random[49];
          for (int i = 0; i < k * k; ++i) {
            all[i] = 16;
            checker[i] = static_cast<std::int8_t>(i % 2 == 0 ? 16 : -16);
            sparse[i] = static_cast<std::int8_t>(i % 5 == 0 ? -16 : 0);
            random[i] = static_cast<std::int8_t>(rng.range(-16, 16));
          }
          for (const std::int8_t* coef : {all, checker, sparse, random}) {
            const int saturated = expect_convolution_matches(m, coef, k, *scratch);
            if (lo == 32512 && coef == all) {
              EXPECT_GT(saturated, 0) << "k=" << k << " w=" << w;
            }
          }
        }
}

template <int N>
void run_network(const median_net::Network<N>& net, Elem* v) {
  for (int s = 0; s < net.count; ++s) {
    const median_net::Step& st = net.steps[s];
    const Elem lo = std::min(v[st.a], v[st.b]), hi = std::max(v[st.a], v[st.b]);
    if (st.kind != median_net::Kind::MaxOnly) v[st.a] = lo;
    if (st.kind != median_net::Kind::MinOnly) v[st.b] = hi;
  }
}

TEST(KernelsReference, MedianNetworksSelectTheMedianOfEveryInput) {
  // The 0-1 principle: exhaustive for 3x3, random 0/1 inputs for 5x5; random values for 7x7.
  constexpr auto net9 = median_net::build<9>();
  for (int bits = 0; bits < (1 << 9); ++bits) {
    Elem v[9];
    int ones = 0;
    for (int i = 0; i < 9; ++i) ones += (v[i] = static_cast<Elem>((bits >> i) & 1));
    run_network(net9, v);
    ASSERT_EQ(v[net9.out], ones >= 5 ? 1 : 0) << bits;
  }
  constexpr auto net25 = median_net::build<25>();
  TestRng bits_rng(76);
  for (int t = 0; t < 100000; ++t) {
    const std::uint64_t bits = bits_rng.next();
    Elem v[25];
    int ones = 0;
    for (int i = 0; i < 25; ++i) ones += (v[i] = static_cast<Elem>((bits >> i) & 1));
    run_network(net25, v);
    ASSERT_EQ(v[net25.out], ones >= 13 ? 1 : 0) << bits;
  }
  constexpr auto net49 = median_net::build<49>();
  TestRng rng(77);
  for (int t = 0; t < 20000; ++t) {
    Elem v[49], sorted[49];
    for (int i = 0; i < 49; ++i) sorted[i] = v[i] = static_cast<Elem>(rng.range(-5, 5));
    run_network(net49, v);
    std::nth_element(sorted, sorted + 24, sorted + 49);
    ASSERT_EQ(v[net49.out], sorted[24]);
  }
  EXPECT_LE(net9.min_max_ops(), 40);  // optimal: 19 compare-exchanges
}

// The host's paired 5x5 and 7x7 medians (kernels/median_avx2.cpp, MedianPairs): the
// shared columns' K + 1 middle ranks, then each window's merge with its own
// column. By the 0-1 principle on sorted columns (a column of 0s and 1s is
// its count of 1s), exhaustively: every count of the K - 1 shared columns,
// and for the merge every count of each run.
template <int K>
void check_median_pairs() {
  constexpr int kShared = K * (K - 1), kMedian = (K * K - 1) / 2, kFirst = kMedian - K;
  constexpr auto shared = median_net::build_columns_ranks<K - 1, K, kFirst, kMedian>();
  constexpr auto finish = median_net::build_runs_median<K + 1, K>();
  int combos = 1;
  for (int c = 0; c < K - 1; ++c) combos *= K + 1;
  for (int code = 0; code < combos; ++code) {
    Elem v[kShared];
    int ones = 0;
    for (int c = 0, rest = code; c < K - 1; ++c, rest /= K + 1) {
      const int column_ones = rest % (K + 1);  // sorted: the ones at the top
      for (int r = 0; r < K; ++r) v[c * K + r] = static_cast<Elem>(r >= K - column_ones);
      ones += column_ones;
    }
    run_network(shared, v);
    for (int rank = kFirst; rank <= kMedian; ++rank)
      ASSERT_EQ(v[shared.rank_slot[rank]], rank >= kShared - ones ? 1 : 0) << "K=" << K << " code " << code;
  }
  for (int a = 0; a <= K + 1; ++a)
    for (int b = 0; b <= K; ++b) {
      Elem v[2 * K + 1];
      for (int r = 0; r <= K; ++r) v[r] = static_cast<Elem>(r >= K + 1 - a);
      for (int r = 0; r < K; ++r) v[K + 1 + r] = static_cast<Elem>(r >= K - b);
      run_network(finish, v);
      ASSERT_EQ(v[finish.out], a + b >= K + 1 ? 1 : 0) << "K=" << K << " " << a << " " << b;
    }
  EXPECT_LT(shared.min_max_ops() / 2 + finish.min_max_ops(),
            median_net::build_columns_median<K>().min_max_ops() / 2);  // under half the merge's work a pixel
}

TEST(KernelsReference, PairedMedianNetworksKeepTheRanksThatCanBeEitherWindowsMedian) {
  check_median_pairs<5>();
  check_median_pairs<7>();
}

// The paired route end to end, on widths either side of its steps (64 pixels
// a pair of byte vectors, 32 of 16-bit ones) and beside them the inputs the
// other routes take.
TEST(KernelsReference, PairedMediansMatchTheDefinitionOnEveryWidthAroundTheirSteps) {
  auto scratch = std::make_unique<kernels::FilterScratch>();
  TestRng rng(78);
  for (int w : {31, 32, 33, 63, 64, 65, 95, 96, 127, 128, 129, 159, 160})
    for (const auto& [lo, hi] : {std::pair{0, 255}, std::pair{-40, 40}, std::pair{-32768, 32767}}) {
      const Matrix m = spanning(rng, Case{w, 9, lo, hi});
      std::vector<Elem> out(m.v.size());
      for (int k : {5, 7}) {
        kernels::filter(kernels::Filter::Median, m.v.data(), m.w, m.h, k, out.data(), *scratch);
        for (int y = 0; y < m.h; ++y)
          for (int x = 0; x < m.w; ++x)
            ASSERT_EQ(out[y * m.w + x], reference(kernels::Filter::Median, m, x, y, k))
                << "k=" << k << " " << m.w << "x" << m.h << " in [" << lo << ", " << hi << "] at " << x << "," << y;
      }
    }
}

}  // namespace
}  // namespace korevo
