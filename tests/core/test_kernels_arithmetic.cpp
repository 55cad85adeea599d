// The element-wise arithmetic, THRESH, the centres of gravity and DIV
// against their definitions, over the whole int16 range (every pair, for
// DIV's vector route). Runs on the XScale build too.
#include <gtest/gtest.h>

#include "kernel_definitions.hpp"

namespace korevo {
namespace {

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

// Both centres of gravity and MMEAN against their definitions: weights
// max(v, 0), the weighted mean index mapped to -1 .. +1, rounded half away
// from zero; the plain mean, rounded the same way; on
// sizes with and without a tail of the host's 16-element steps, on the
// extremes of an element and on random and sparse matrices.
TEST(KernelsReference, CentresOfGravityAndTheMeanMatchTheirDefinitions) {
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
  // MMEAN: the mean in Q16.16, rounded to nearest, ties away from zero.
  const auto mean_definition = [](const std::vector<Elem>& m) -> Fixed {
    std::int64_t sum = 0;
    for (const Elem v : m) sum += v;
    const std::int64_t num = sum * kOne, n = static_cast<std::int64_t>(m.size());
    const std::int64_t q = (2 * std::abs(num) + n) / (2 * n);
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
      EXPECT_EQ(kernels::matrix_mean(m.data(), w * h), mean_definition(m)) << w << "x" << h << " " << fill;
    }
  // Longer than any matrix, at both extremes: sums past what 32-bit lanes hold.
  for (const Elem v : {static_cast<Elem>(kElemMin), static_cast<Elem>(kElemMax)}) {
    const std::vector<Elem> m(600001, v);
    EXPECT_EQ(kernels::matrix_mean(m.data(), static_cast<int>(m.size())), mean_definition(m)) << v;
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
