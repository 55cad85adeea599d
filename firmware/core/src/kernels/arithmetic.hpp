#pragma once
// The element-wise arithmetic's scalar definitions (saturation, rounding,
// division), shared by the portable routes and the AVX2 routes' tails.
#include "common.hpp"

namespace korevo::kernels {
namespace {

// Nearest integer of p / 65536, ties away from zero (the robot's route;
// the host's multiplies split it in 32-bit halves).
[[maybe_unused]] KOREVO_INLINE std::int64_t round_q16(std::int64_t p) {
  return p >= 0 ? (p + 32768) >> 16 : -((32768 - p) >> 16);
}

// Saturating 16-bit add and subtract computed in 16 bits (wrap, then detect
// the overflow from the signs), which vectorises to twice as many lanes as the
// widening form. Equal to sat_elem(a + b) and sat_elem(a - b); a core without
// a vector unit (the XScale) is faster with those, so the choice is the
// target's (same results, tested on both; kVectorUnit above).
KOREVO_INLINE Elem sat_add16(Elem a, Elem b) {
  const std::uint16_t ua = static_cast<std::uint16_t>(a), ub = static_cast<std::uint16_t>(b);
  const std::uint16_t r = static_cast<std::uint16_t>(ua + ub);
  const std::uint16_t overflow = static_cast<std::uint16_t>(~(ua ^ ub) & (ua ^ r));
  const std::uint16_t saturated = static_cast<std::uint16_t>((ua >> 15) + 0x7FFF);
  return static_cast<Elem>(static_cast<std::int16_t>(overflow) < 0 ? saturated : r);
}
KOREVO_INLINE Elem sat_sub16(Elem a, Elem b) {
  const std::uint16_t ua = static_cast<std::uint16_t>(a), ub = static_cast<std::uint16_t>(b);
  const std::uint16_t r = static_cast<std::uint16_t>(ua - ub);
  const std::uint16_t overflow = static_cast<std::uint16_t>((ua ^ ub) & (ua ^ r));
  const std::uint16_t saturated = static_cast<std::uint16_t>((ua >> 15) + 0x7FFF);
  return static_cast<Elem>(static_cast<std::int16_t>(overflow) < 0 ? saturated : r);
}

// Saturating product from its low and high 16-bit halves (what vector units
// multiply natively): in range exactly when the high half is the low half's
// sign extension. Equal to sat_elem(a * b).
KOREVO_INLINE Elem sat_mul16(Elem a, Elem b) {
  const std::int32_t p = std::int32_t{a} * b;
  const auto lo = static_cast<std::int16_t>(p);
  const auto hi = static_cast<std::int16_t>(p >> 16);
  const auto saturated = static_cast<std::int16_t>((hi >> 15) ^ 0x7FFF);
  return hi == static_cast<std::int16_t>(lo >> 15) ? lo : saturated;
}

KOREVO_INLINE Elem div_elem(std::int32_t a, std::int32_t b) {
  if (b == 0) return 1;
  return sat_elem(static_cast<std::int32_t>(div_round(a, b)));
}

// div_elem without a division, for the XScale (no divide instruction; the
// 64-bit one is a library call of about 80 instructions): floor(x / d) for
// divisors up to 1024 from an exact reciprocal in a 4 KB table, x * m >> 32
// with m = floor(2^32 / d) + 1, exact while x * d < 2^32 (here x <= 2^15,
// d <= 2^10); beyond, the quotient is under 32 and five restoring steps
// find it. The remainder then rounds it, ties away from zero. For d = 1 the
// table holds 2^32 - 1, which gives x - 1 with remainder 1, and the rounding
// adds the 1 back. Camera-like divisors take the table; the profile is
// estimated on them.
inline constexpr std::uint32_t kReciprocalDivisors = 1024;
struct ReciprocalTable {
  std::uint32_t m[kReciprocalDivisors + 1];
};
constexpr ReciprocalTable make_reciprocals() {
  ReciprocalTable t{};
  t.m[1] = 0xFFFFFFFFu;
  for (std::uint32_t d = 2; d <= kReciprocalDivisors; ++d)
    t.m[d] = static_cast<std::uint32_t>((std::uint64_t{1} << 32) / d + 1);
  return t;
}
constexpr ReciprocalTable kReciprocals = make_reciprocals();

// The quotient comes back in 32 bits (within Elem's range): returned as an
// Elem, the XScale build sign-extended it before each 16-bit store, two
// instructions of 32 a pixel. (Unused on a host built without the AVX2
// clones, whose portable route divides.)
[[maybe_unused]] KOREVO_INLINE std::int32_t div_elem_by_reciprocal(std::int32_t a, std::int32_t b) {
  // b = 0 goes through (m[0] = 0: q = 0, r = x) and the rounding makes q = 1,
  // kept positive: the protected division's 1, without a branch.
  const std::int32_t sa = a >> 31, sb = b >> 31;  // -1 where negative
  const std::uint32_t x = static_cast<std::uint32_t>((a ^ sa) - sa), d = static_cast<std::uint32_t>((b ^ sb) - sb);
  std::uint32_t q, r;
  if (d <= kReciprocalDivisors) {
    q = static_cast<std::uint32_t>((std::uint64_t{x} * kReciprocals.m[d]) >> 32);
    r = x - q * d;
  } else {
    q = 0;
    r = x;
    for (int k = 4; k >= 0; --k) {
      const std::uint32_t t = d << k;
      if (r >= t) {
        r -= t;
        q |= 1u << k;
      }
    }
  }
  q += 2 * r >= d;
  const std::int32_t sign = b == 0 ? 0 : sa ^ sb;
  const std::int32_t v = (static_cast<std::int32_t>(q) ^ sign) - sign;  // in [-32768, 32768]
  return std::min(v, std::int32_t{kElemMax});
}

// multiply_q16 for |s| < 1 (MUL by a fraction; DIV by any |s| > 1, as its
// reciprocal), s = +-b / 65536: q = (|m| b + 2^15) >> 16 from the 16 x 16
// product's halves, the high half plus the low half's top bit, in 16-bit
// lanes. q <= 32768 (|m| = 32768, b = 65535), so only a positive result
// saturates. gcc keeps the portable loop in 32-bit lanes, hence the AVX2
// route; both are tested against the definition on every int16 element.
[[maybe_unused]] KOREVO_INLINE Elem multiply_fraction_elem(Elem m, std::uint16_t b, bool s_negative) {
  const auto v = static_cast<std::uint16_t>(m);
  const auto v_sign = static_cast<std::uint16_t>(static_cast<std::int16_t>(v) >> 15);
  const auto a = static_cast<std::uint16_t>((v ^ v_sign) - v_sign);  // |m|, 32768 as 0x8000
  const std::uint32_t p = std::uint32_t{a} * b;
  const auto q = static_cast<std::uint16_t>((p >> 16) + ((p & 0xFFFFu) >> 15));
  const bool negative = (v_sign != 0) != s_negative;
  return static_cast<Elem>(negative ? static_cast<std::uint16_t>(0u - q) : std::min<std::uint16_t>(q, 32767));
}

}  // namespace
}  // namespace korevo::kernels
