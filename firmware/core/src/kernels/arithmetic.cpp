// THRESH and the element-wise arithmetic (ADD, SUB, MUL, DIV) of matrices
// with matrices and with scalars.
#include "arithmetic.hpp"
#include "avx2.hpp"
#include "common.hpp"

namespace korevo::kernels {

KOREVO_VECTOR_CLONES void threshold(const Elem* src, int n, Fixed t, Elem* out) {
  // For an integer m, m > t exactly when m > floor(t).
  const std::int32_t ft = t >> kFracBits;
  if (ft >= kElemMax) {
    std::fill(out, out + n, Elem{0});
    return;
  }
  if (ft < kElemMin) {
    std::fill(out, out + n, Elem{255});
    return;
  }
  const Elem limit = static_cast<Elem>(ft);  // comparing in 16 bits vectorises well
  for (int i = 0; i < n; ++i) out[i] = src[i] > limit ? Elem{255} : Elem{0};
}

KOREVO_VECTOR_CLONES void arith_mm(Arith op, const Elem* a, const Elem* b, int n, Elem* out) {
  switch (op) {
    case Arith::Add:
      if constexpr (kVectorUnit)
        for (int i = 0; i < n; ++i) out[i] = sat_add16(a[i], b[i]);
      else
        for (int i = 0; i < n; ++i) out[i] = sat_elem(a[i] + b[i]);
      break;
    case Arith::Sub:
      if constexpr (kVectorUnit)
        for (int i = 0; i < n; ++i) out[i] = sat_sub16(a[i], b[i]);
      else
        for (int i = 0; i < n; ++i) out[i] = sat_elem(a[i] - b[i]);
      break;
    case Arith::Mul:
      if constexpr (kVectorUnit)
        for (int i = 0; i < n; ++i) out[i] = sat_mul16(a[i], b[i]);
      else
        for (int i = 0; i < n; ++i) out[i] = sat_elem(a[i] * b[i]);
      break;
    case Arith::Div:
#if defined(KOREVO_AVX2_DISPATCH)
      if (has_avx2()) {
        divide_avx2(a, b, n, out);
        break;
      }
#endif
      if constexpr (kVectorUnit)
        for (int i = 0; i < n; ++i) out[i] = div_elem(a[i], b[i]);
      else
        for (int i = 0; i < n; ++i) out[i] = static_cast<Elem>(div_elem_by_reciprocal(a[i], b[i]));
      break;
  }
}

namespace {
// out[i] = table[m[i]] for n elements all within 0..255, one at a time:
// gcc's vectorisation of the loop (lanes extracted and inserted one by one)
// and AVX2's gathers both ran slower than scalar loads, measured. (Only
// gcc builds the host's release; clang, the fuzz build's, may vectorise.)
#if defined(__GNUC__) && !defined(__clang__)
__attribute__((optimize("no-tree-vectorize")))
#endif
void look_up(const Elem* m, int n, const Elem* table, Elem* out) {
#pragma GCC unroll 8
  for (int i = 0; i < n; ++i) out[i] = table[static_cast<std::uint16_t>(m[i])];
}

KOREVO_INLINE void multiply_fraction(const Elem* m, std::uint16_t b, bool s_negative, int n, Elem* out) {
#if defined(KOREVO_AVX2_DISPATCH)
  if (has_avx2()) {
    multiply_fraction_avx2(m, b, s_negative, n, out);
    return;
  }
#endif
  for (int i = 0; i < n; ++i) out[i] = multiply_fraction_elem(m[i], b, s_negative);
}

// sat(round_q16(m * s)) for each element: MUL by a scalar, and DIV by one
// as a multiply by its reciprocal.
KOREVO_INLINE void multiply_q16(const Elem* m, Fixed s, int n, Elem* out) {
  if constexpr (kVectorUnit) {
    // The host, in 32-bit lanes: with a = |m|, b = |s| = bh 2^16 + bl,
    // round_q16 is sign (a bh + (a bl + 2^15) >> 16), both terms below
    // 2^31, then saturated: the same integers as the 64-bit product.
    const std::uint32_t b = s < 0 ? 0u - static_cast<std::uint32_t>(s) : static_cast<std::uint32_t>(s);
    const std::uint32_t bh = b >> 16, bl = b & 0xFFFFu;
    if (bh == 0) {
      multiply_fraction(m, static_cast<std::uint16_t>(bl), s < 0, n, out);
      return;
    }
    for (int i = 0; i < n; ++i) {
      const std::int32_t v = m[i];
      const auto a = static_cast<std::uint32_t>(v < 0 ? -v : v);
      const std::uint32_t q = a * bh + ((a * bl + 32768u) >> 16);
      const bool negative = (v < 0) != (s < 0);
      out[i] = negative ? static_cast<Elem>(-static_cast<std::int32_t>(std::min<std::uint32_t>(q, 32768u)))
                        : static_cast<Elem>(std::min<std::uint32_t>(q, 32767u));
    }
  } else {
    for (int i = 0; i < n; ++i) out[i] = sat_elem64(round_q16(std::int64_t{m[i]} * s));
  }
}
}  // namespace

KOREVO_VECTOR_CLONES void arith_ms(Arith op, const Elem* m, Fixed s, bool scalar_first, int n, Elem* out) {
  switch (op) {
    case Arith::Add:
    case Arith::Sub: {
      // The scalar joins the matrix as the nearest integer (clamped: beyond
      // +-65536 every result saturates anyway).
      const std::int32_t si = std::clamp(fixed_round(s), -65536, 65536);
      if (kVectorUnit && si >= kElemMin && si <= kElemMax) {  // 16-bit saturating lanes, same results
        const auto e = static_cast<Elem>(si);
        if (op == Arith::Add)
          for (int i = 0; i < n; ++i) out[i] = sat_add16(m[i], e);
        else if (scalar_first)
          for (int i = 0; i < n; ++i) out[i] = sat_sub16(e, m[i]);
        else
          for (int i = 0; i < n; ++i) out[i] = sat_sub16(m[i], e);
      } else if (op == Arith::Add)
        for (int i = 0; i < n; ++i) out[i] = sat_elem(m[i] + si);
      else if (scalar_first)
        for (int i = 0; i < n; ++i) out[i] = sat_elem(si - m[i]);
      else
        for (int i = 0; i < n; ++i) out[i] = sat_elem(m[i] - si);
      break;
    }
    case Arith::Mul:
      multiply_q16(m, s, n, out);
      break;
    case Arith::Div:
      if (scalar_first) {  // s / m, element by element
        const auto quotient = [s](Elem v) {
          return v == 0 ? Elem{1} : sat_elem64(div_round(s, std::int64_t{v} * kOne));
        };
        if (kVectorUnit && n >= 1024) {
          // The host: a 64-bit division per element was a third of an
          // evolution's time. An image's elements lie in 0..255, so for a
          // whole matrix each of those is divided once, up front (the same
          // function: the same results), and the elements are looked up.
          // (Filling the table as values appeared, behind a check per
          // element, ran at half this speed.) Short vectors
          // keep the plain loop; the robot keeps it too, as its profile
          // measured.
          std::array<Elem, 256> table;
          for (int v = 0; v < 256; ++v) table[static_cast<std::size_t>(v)] = quotient(static_cast<Elem>(v));
          const auto [lo, hi] = value_range(m, n);
          if (lo >= 0 && hi <= 255) {  // every element in the table: no test per element
            look_up(m, n, table.data(), out);
          } else {
            for (int i = 0; i < n; ++i) {
              const Elem v = m[i];
              out[i] = static_cast<std::uint16_t>(v) < 256 ? table[static_cast<std::uint16_t>(v)] : quotient(v);
            }
          }
        } else {
          for (int i = 0; i < n; ++i) out[i] = quotient(m[i]);
        }
      } else if (s > -kDivTiny && s < kDivTiny) {  // protected: a tiny divisor gives 1
        std::fill(out, out + n, Elem{1});
      } else {  // m / s as m * (1 / s): one division, then multiplies
        multiply_q16(m, fixed_div(kOne, s), n, out);
      }
      break;
  }
}

}  // namespace korevo::kernels
