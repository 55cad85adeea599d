// The image kernels against plain brute-force definitions (replicated
// borders, exact integer rounding) over the whole int16 range and odd sizes.
// Needs nothing beyond the standard library, so it runs on the XScale build too.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <utility>
#include <vector>

#include "korevo/core/kernels.hpp"
#include "korevo/core/median_network.hpp"
#include "test_support.hpp"

namespace korevo {
namespace {

using test::Matrix;
using test::TestRng;

std::int64_t floor_div(std::int64_t a, std::int64_t b) {  // b > 0
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

std::vector<std::int32_t> window(const Matrix& m, int x, int y, int k) {
  std::vector<std::int32_t> v;
  for (int dy = -k / 2; dy <= k / 2; ++dy)
    for (int dx = -k / 2; dx <= k / 2; ++dx)
      v.push_back(m.at(std::clamp(x + dx, 0, m.w - 1), std::clamp(y + dy, 0, m.h - 1)));
  return v;
}

Elem reference(kernels::Filter f, const Matrix& m, int x, int y, int k) {
  std::vector<std::int32_t> v = window(m, x, y, k);
  const std::int64_t n = static_cast<std::int64_t>(v.size());
  switch (f) {
    case kernels::Filter::Max:
      return static_cast<Elem>(*std::max_element(v.begin(), v.end()));
    case kernels::Filter::Min:
      return static_cast<Elem>(*std::min_element(v.begin(), v.end()));
    case kernels::Filter::Median:
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
      return static_cast<Elem>(v[v.size() / 2]);
    case kernels::Filter::Mean: {
      std::int64_t s = 0;
      for (auto e : v) s += e;
      return static_cast<Elem>(floor_div(2 * s + n, 2 * n));  // floor(s / n + 1/2)
    }
    case kernels::Filter::Stdv: {
      std::int64_t s1 = 0, s2 = 0;
      for (auto e : v) {
        s1 += e;
        s2 += std::int64_t{e} * e;
      }
      const std::int64_t q = 4 * (n * s2 - s1 * s1);
      // floor(sqrt(var) + 1/2): start from the floating estimate, settle exactly.
      std::int64_t r = std::llround(std::sqrt(static_cast<double>(q) / 4.0) / static_cast<double>(n));
      while (r > 0 && q < (2 * r - 1) * (2 * r - 1) * n * n) --r;
      while (q >= (2 * r + 1) * (2 * r + 1) * n * n) ++r;
      return static_cast<Elem>(std::min<std::int64_t>(r, 32767));
    }
  }
  return 0;
}

struct Case {
  int w, h, lo, hi;
};

const Case kCases[] = {{1, 1, 0, 255},
                       {2, 3, 0, 255},
                       {7, 1, -50, 50},
                       {1, 9, 0, 255},
                       {13, 9, 0, 255},
                       {13, 9, -32768, 32767},
                       {40, 30, -32768, 32767},
                       {160, 120, 0, 255},
                       // STDV's bounds: |x| <= 255 (9-bit roots), up to 32768 / 49 (16-bit), 0/1 edges
                       {30, 20, -255, 255},
                       {30, 20, -668, 668},
                       {30, 20, 0, 1},
                       // MEDIAN's routes: spans of exactly 256 values (a histogram on the robot) anywhere
                       // in the range, and one more (a network)
                       {21, 17, -300, -45},
                       {19, 23, 32512, 32767},
                       {25, 15, -32768, -32513},
                       {23, 11, 10, 266},
                       // the same on the host's vector routes: whole blocks of 16 and 32 pixels and a tail
                       {37, 9, 32512, 32767},
                       {45, 7, -32768, -32513},
                       {33, 8, -128, 127},
                       {50, 6, -129, 127},
                       // STDV's host vector route, 32 pixels a step and the last step overlapping: 16-bit
                       // steps for |x| <= 255, 32-bit ones beyond, up to the narrow bound of 7x7, 5x5, 3x3
                       {32, 5, -255, 255},
                       {71, 6, -255, 255},
                       {96, 4, 0, 1},
                       {40, 9, -256, 255},
                       {45, 7, -667, 667},
                       {48, 5, -1309, 1309},
                       {64, 6, -3639, 3639}};

// A random matrix that holds both ends of its range, so that a span is
// exactly the case's.
Matrix spanning(TestRng& rng, const Case& c) {
  Matrix m = test::random_matrix(rng, c.w, c.h, c.lo, c.hi);
  m.v.front() = static_cast<Elem>(c.lo);
  m.v.back() = static_cast<Elem>(c.hi);
  return m;
}

// A THRESH output: 0 and 255 in blobs, where the median jumps across the
// whole histogram.
Matrix binary_blobs(TestRng& rng, int w, int h) {
  Matrix m = test::random_matrix(rng, w, h, 0, 0);
  const int cx = rng.range(0, w), cy = rng.range(0, h), r = rng.range(2, 9);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      m.v[static_cast<std::size_t>(y * w + x)] =
          (x - cx) * (x - cx) + (y - cy) * (y - cy) < r * r || (x / 5 + y / 7) % 3 == 0 ? 255 : 0;
  return m;
}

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

TEST(KernelsReference, ArithmeticOnTheWholeRange) {
  TestRng rng(13);
  const Matrix a = test::random_matrix(rng, 64, 64, -32768, 32767);
  Matrix b = test::random_matrix(rng, 64, 64, -32768, 32767);
  for (int i = 0; i < 64; ++i) b.v[i * 7] = 0;
  std::vector<Elem> out(a.v.size());
  const int n = static_cast<int>(a.v.size());
  kernels::arith_mm(kernels::Arith::Add, a.v.data(), b.v.data(), n, out.data());
  for (int i = 0; i < n; ++i) ASSERT_EQ(out[i], sat_elem(a.v[i] + b.v[i]));
  kernels::arith_mm(kernels::Arith::Sub, a.v.data(), b.v.data(), n, out.data());
  for (int i = 0; i < n; ++i) ASSERT_EQ(out[i], sat_elem(a.v[i] - b.v[i]));
  kernels::arith_mm(kernels::Arith::Mul, a.v.data(), b.v.data(), n, out.data());
  for (int i = 0; i < n; ++i) ASSERT_EQ(out[i], sat_elem64(std::int64_t{a.v[i]} * b.v[i]));
  kernels::arith_mm(kernels::Arith::Div, a.v.data(), b.v.data(), n, out.data());
  for (int i = 0; i < n; ++i) {
    if (b.v[i] == 0) {
      ASSERT_EQ(out[i], 1);
      continue;
    }
    const double q = static_cast<double>(a.v[i]) / b.v[i];
    const double r = q >= 0 ? std::floor(q + 0.5) : -std::floor(-q + 0.5);  // ties away from zero
    ASSERT_EQ(out[i], sat_elem64(static_cast<std::int64_t>(r))) << a.v[i] << "/" << b.v[i];
  }
}

// MUL by a scalar against its definition (the Q16.16 product rounded half
// away from zero, saturated) on every int16 element, at scalars on both
// sides of every 16-bit boundary: the host computes it in 32-bit halves.
TEST(KernelsReference, MultiplicationOfEveryElementByAScalar) {
  std::vector<Elem> every(65536), out(65536);
  for (int i = 0; i < 65536; ++i) every[static_cast<std::size_t>(i)] = static_cast<Elem>(i - 32768);
  std::vector<Fixed> scalars{0, INT32_MAX, INT32_MIN, INT32_MIN + 1, 300 * kOne, -300 * kOne, kOne / 2, -kOne / 2};
  for (const Fixed base : {1, 32767, 32768, 65535, 65536, 65537, 131071, 8388608, 1073741823})
    for (const Fixed sign : {1, -1}) scalars.push_back(sign * base);
  TestRng rng(31);
  for (int k = 0; k < 8; ++k) scalars.push_back(static_cast<Fixed>(static_cast<std::uint32_t>(rng.next())));
  // 65536 elements, and the last 65521 (not a whole number of vectors: the
  // host's scalar tail takes the last 1 to 15).
  for (const Fixed s : scalars)
    for (const int from : {0, 15}) {
      const int n = 65536 - from;
      kernels::arith_ms(kernels::Arith::Mul, every.data() + from, s, false, n, out.data());
      for (int i = 0; i < n; ++i) {
        const Elem e = every[static_cast<std::size_t>(from + i)];
        const std::int64_t p = std::int64_t{e} * s;
        const std::int64_t q = p >= 0 ? (p + 32768) / 65536 : -((32768 - p) / 65536);
        ASSERT_EQ(out[static_cast<std::size_t>(i)], sat_elem64(q)) << e << " * " << s;
      }
    }
}

// DIV scalar by matrix, s / m, against its definition (1 where m is 0,
// rounded half away from zero, saturated) on every int16 divisor and on a
// camera-like image whose values repeat, for dividends at the edges: the
// host divides each of 0..255 once a call, the robot every element.
// DIV of every int16 element by a scalar: the element times the scalar's
// protected reciprocal in Q16.16, rounded half away from zero, saturated; a
// divisor under 1/256 in magnitude gives 1.
TEST(KernelsReference, DivisionOfEveryElementByAScalar) {
  std::vector<Elem> every(65536), out(65536);
  for (int i = 0; i < 65536; ++i) every[static_cast<std::size_t>(i)] = static_cast<Elem>(i - 32768);
  std::vector<Fixed> scalars{INT32_MAX, INT32_MIN, kDivTiny, kDivTiny - 1, -kDivTiny, 1 - kDivTiny, 0,
                             kOne,      -kOne,     3 * kOne, 242 * kOne,   kOne / 3,  -kOne / 7};
  TestRng rng(37);
  for (int k = 0; k < 8; ++k) scalars.push_back(static_cast<Fixed>(static_cast<std::uint32_t>(rng.next())));
  for (const Fixed s : scalars) {
    kernels::arith_ms(kernels::Arith::Div, every.data(), s, false, 65536, out.data());
    const bool tiny = s > -kDivTiny && s < kDivTiny;
    const std::int64_t inv = fixed_div(kOne, s);
    for (int i = 0; i < 65536; ++i) {
      const std::int64_t p = std::int64_t{every[static_cast<std::size_t>(i)]} * inv;
      const std::int64_t q = p >= 0 ? (p + 32768) / 65536 : -((32768 - p) / 65536);
      ASSERT_EQ(out[static_cast<std::size_t>(i)], tiny ? Elem{1} : sat_elem64(q))
          << every[static_cast<std::size_t>(i)] << " / " << s;
    }
  }
}

TEST(KernelsReference, DivisionOfAScalarByEveryElement) {
  // A short vector too: the host takes another route below 1024 elements.
  std::vector<Elem> every(65536), image(4800), short_row(100), out(65536);
  for (int i = 0; i < 65536; ++i) every[static_cast<std::size_t>(i)] = static_cast<Elem>(i - 32768);
  TestRng rng(29);
  for (Elem& v : image) v = static_cast<Elem>(rng.range(0, 255));
  for (Elem& v : short_row) v = static_cast<Elem>(rng.range(-300, 300));
  std::vector<Fixed> dividends{
      0,          1,           -1,           kOne / 2,  -kOne / 2, kOne,         -kOne, 3 * kOne / 2,
      230 * kOne, -230 * kOne, 32767 * kOne, INT32_MAX, INT32_MIN, INT32_MIN + 1};
  for (int k = 0; k < 8; ++k) dividends.push_back(static_cast<Fixed>(static_cast<std::uint32_t>(rng.next())));
  const auto definition = [](Fixed s, Elem m) -> Elem {
    if (m == 0) return 1;
    const std::int64_t num = s < 0 ? -std::int64_t{s} : s, den = std::int64_t{m < 0 ? -m : m} * kOne;
    const std::int64_t q = (2 * num + den) / (2 * den);  // |s / m| rounded half up
    return sat_elem64((s < 0) != (m < 0) ? -q : q);
  };
  for (const Fixed s : dividends) {
    for (const std::vector<Elem>* m : {&every, &image, &short_row}) {
      const int n = static_cast<int>(m->size());
      kernels::arith_ms(kernels::Arith::Div, m->data(), s, true, n, out.data());
      for (int i = 0; i < n; ++i) ASSERT_EQ(out[i], definition(s, (*m)[i])) << s << " / " << (*m)[i];
    }
  }
}

// Both centres of gravity against their definition: weights max(v, 0), the
// weighted mean index mapped to -1 .. +1, rounded half away from zero; on
// sizes with and without a tail of the host's 16-element steps, on the
// extremes of an element and on random and sparse matrices.
TEST(KernelsReference, CentresOfGravityMatchTheirDefinition) {
  const auto definition = [](const std::vector<Elem>& m, int w, int h, bool across) -> Fixed {
    std::int64_t total = 0, weighted = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::int64_t v = std::max<Elem>(m[static_cast<std::size_t>(y * w + x)], 0);
        total += v;
        weighted += v * (across ? x : y);
      }
    const int extent = across ? w : h;
    if (total == 0 || extent <= 1) return 0;
    const std::int64_t num = (2 * weighted - (extent - 1) * total) * kOne, den = (extent - 1) * total;
    const std::int64_t q = (2 * std::abs(num) + den) / (2 * den);
    return static_cast<Fixed>(num < 0 ? -q : q);
  };
  TestRng rng(31);
  const std::vector<std::pair<int, int>> sizes{
      {kMaxWidth, kMaxHeight}, {160, 120}, {17, 5}, {16, 1}, {1, 16}, {31, 33}, {1, 1}, {48, 2}};
  for (const auto& [w, h] : sizes)
    for (int fill = 0; fill < 5; ++fill) {
      std::vector<Elem> m(static_cast<std::size_t>(w) * h);
      for (Elem& v : m) {
        switch (fill) {
          case 0:
            v = kElemMax;
            break;  // the largest sums
          case 1:
            v = static_cast<Elem>(rng.range(kElemMin, kElemMax));
            break;
          case 2:
            v = static_cast<Elem>(rng.range(0, 255));
            break;
          case 3:
            v = rng.range(0, 99) == 0 ? kElemMax : kElemMin;
            break;  // a few bright points
          default:
            v = static_cast<Elem>(-rng.range(0, 1000));
            break;  // empty: the centre
        }
      }
      EXPECT_EQ(kernels::center_of_gravity_h(m.data(), w, h), definition(m, w, h, true))
          << w << "x" << h << " " << fill;
      EXPECT_EQ(kernels::center_of_gravity_v(m.data(), w, h), definition(m, w, h, false))
          << w << "x" << h << " " << fill;
    }
}

// DIV matrix by matrix against its definition on every dividend, for the
// divisors where a route could go wrong: the smallest, both sides of the
// table's end (1024), powers of two and their neighbours, the largest, and
// random ones; and on every divisor for a few dividends.
TEST(KernelsReference, DivisionOfEveryDividendByTheDivisorsAtEveryEdge) {
  std::vector<Elem> divisors = {0,    1,    2,    3,    5,    7,    255,   256,   257,   1000,  1023,
                                1024, 1025, 1026, 2047, 2048, 2049, 16383, 16384, 32767, -32768};
  TestRng rng(14);
  for (int i = 0; i < 12; ++i) divisors.push_back(static_cast<Elem>(rng.range(-32768, 32767)));
  const std::size_t n = 65536;
  std::vector<Elem> a(n), b(n), out(n);
  for (std::size_t i = 0; i < n; ++i) a[i] = static_cast<Elem>(static_cast<int>(i) - 32768);
  auto expect_definition = [&](const char* what) {
    kernels::arith_mm(kernels::Arith::Div, a.data(), b.data(), static_cast<int>(n), out.data());
    for (std::size_t i = 0; i < n; ++i) {
      const Elem want = b[i] == 0 ? Elem{1} : sat_elem64(div_round(a[i], b[i]));
      ASSERT_EQ(out[i], want) << what << ": " << a[i] << " / " << b[i];
    }
  };
  for (const Elem d : divisors)
    for (const int sign : {1, -1}) {
      std::fill(b.begin(), b.end(), static_cast<Elem>(std::clamp(sign * int{d}, -32768, 32767)));
      expect_definition("every dividend");
    }
  for (const int dividend : {-32768, -32767, -1025, -3, -1, 0, 1, 2, 511, 512, 513, 32767}) {
    std::fill(a.begin(), a.end(), static_cast<Elem>(dividend));
    for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<Elem>(static_cast<int>(i) - 32768);
    expect_definition("every divisor");
  }
}

// Every divisor of the reciprocal table and past its end, mixed in every
// lane with random dividends, and random pairs over the whole range: each
// route (the host's eight lanes at a time, the robot's table) against the
// definition.
TEST(KernelsReference, DivisionOfMixedPairsAcrossTheTableAndBeyond) {
  TestRng rng(15);
  std::vector<Elem> a, b;
  for (int d = -1100; d <= 1100; ++d)
    for (int k = 0; k < 2048; ++k) {
      a.push_back(static_cast<Elem>(k < 4 ? (k < 2 ? -32768 + k : 32766 + k - 2) : rng.range(-32768, 32767)));
      b.push_back(static_cast<Elem>(d));
    }
  for (int k = 0; k < (1 << 20); ++k) {
    a.push_back(static_cast<Elem>(rng.range(-32768, 32767)));
    b.push_back(static_cast<Elem>(rng.range(-32768, 32767)));
  }
  // Neighbouring lanes on different routes: shuffle the pairs together.
  for (std::size_t i = a.size() - 1; i > 0; --i) {
    const auto j = static_cast<std::size_t>(rng.range(0, static_cast<int>(i)));
    std::swap(a[i], a[j]);
    std::swap(b[i], b[j]);
  }
  std::vector<Elem> out(a.size());
  kernels::arith_mm(kernels::Arith::Div, a.data(), b.data(), static_cast<int>(a.size()) - 3, out.data());  // a tail
  for (std::size_t i = 0; i + 3 < a.size(); ++i) {
    const Elem want = b[i] == 0 ? Elem{1} : sat_elem64(div_round(a[i], b[i]));
    ASSERT_EQ(out[i], want) << a[i] << " / " << b[i] << " at " << i;
  }
}

// DIV matrix by matrix on every int16 pair, on the host's vector route
// (AVX2: the step count a block of 16 takes depends on its quotients, so
// every block of every divisor is checked). The definition is taken
// incrementally for each divisor: q(x) = floor((2x + d) / 2d) rises by one
// each time 2x + d passes a multiple of 2d. About 5 s; the robot's route is
// held to the definition by the tests above. Under the address sanitizer
// (gcc's host-asan preset), which checks memory and not quotients, every
// divisor up to 512 in magnitude, every 61st beyond and the two extremes:
// a thirtieth of the divisors, every dividend still.
TEST(KernelsReference, DivisionOfEveryInt16PairOnTheHostsVectorRoute) {
#if defined(__x86_64__)
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "no AVX2: the portable route, tested above";
#else
  GTEST_SKIP() << "the host's vector route only";
#endif
  const std::size_t n = 65536;  // a[i] = i - 32768
  std::vector<Elem> a(n), b(n), out(n), want(n);
  for (std::size_t i = 0; i < n; ++i) a[i] = static_cast<Elem>(static_cast<int>(i) - 32768);
#if defined(__SANITIZE_ADDRESS__)
  constexpr int kStepBeyond512 = 61;
#else
  constexpr int kStepBeyond512 = 1;
#endif
  for (int divisor = -32768; divisor <= 32767; ++divisor) {
    if (std::abs(divisor) >= 512 && divisor != 32767 && (divisor + 32768) % kStepBeyond512 != 0) continue;
    std::fill(b.begin(), b.end(), static_cast<Elem>(divisor));
    kernels::arith_mm(kernels::Arith::Div, a.data(), b.data(), static_cast<int>(n), out.data());
    if (divisor == 0) {
      std::fill(want.begin(), want.end(), Elem{1});
    } else {
      const std::int32_t d = std::abs(divisor), sign = divisor < 0 ? -1 : 1;
      for (std::int32_t x = 0, q = 0, rest = d; x <= 32768; ++x, rest += 2) {
        if (rest >= 2 * d) {
          rest -= 2 * d;
          ++q;
        }
        if (x <= 32767) want[static_cast<std::size_t>(32768 + x)] = sat_elem(sign * q);  // a = x
        if (x >= 1) want[static_cast<std::size_t>(32768 - x)] = sat_elem(-sign * q);     // a = -x
      }
    }
    if (out != want) {
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(out[i], want[i]) << a[i] << " / " << divisor;
    }
  }
}

}  // namespace
}  // namespace korevo
