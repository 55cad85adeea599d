#pragma once
// Plain brute-force definitions of the image kernels (replicated borders,
// exact integer rounding), and test inputs, shared by the kernel reference
// tests (test_kernels_reference.cpp, test_kernels_arithmetic.cpp).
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

inline std::int64_t floor_div(std::int64_t a, std::int64_t b) {  // b > 0
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

inline std::vector<std::int32_t> window(const Matrix& m, int x, int y, int k) {
  std::vector<std::int32_t> v;
  for (int dy = -k / 2; dy <= k / 2; ++dy)
    for (int dx = -k / 2; dx <= k / 2; ++dx)
      v.push_back(m.at(std::clamp(x + dx, 0, m.w - 1), std::clamp(y + dy, 0, m.h - 1)));
  return v;
}

inline Elem reference(kernels::Filter f, const Matrix& m, int x, int y, int k) {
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
inline Matrix spanning(TestRng& rng, const Case& c) {
  Matrix m = test::random_matrix(rng, c.w, c.h, c.lo, c.hi);
  m.v.front() = static_cast<Elem>(c.lo);
  m.v.back() = static_cast<Elem>(c.hi);
  return m;
}

// A THRESH output: 0 and 255 in blobs, where the median jumps across the
// whole histogram.
inline Matrix binary_blobs(TestRng& rng, int w, int h) {
  Matrix m = test::random_matrix(rng, w, h, 0, 0);
  const int cx = rng.range(0, w), cy = rng.range(0, h), r = rng.range(2, 9);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      m.v[static_cast<std::size_t>(y * w + x)] =
          (x - cx) * (x - cx) + (y - cy) * (y - cy) < r * r || (x / 5 + y / 7) % 3 == 0 ? 255 : 0;
  return m;
}

}  // namespace
}  // namespace korevo
