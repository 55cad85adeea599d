#pragma once
// Integer arithmetic of the evaluation path: Q16.16 scalars and int16 matrix
// elements, saturating, with no undefined behaviour (C++20 defines arithmetic
// right shifts of negative values; no signed overflow is ever reached).
#include <cstdint>
#include <limits>

namespace korevo {

// A scalar is a Q16.16 fixed-point number: value = raw / 65536, range
// [-32768, 32768 - 2^-16].
using Fixed = std::int32_t;
inline constexpr int kFracBits = 16;
inline constexpr Fixed kOne = Fixed{1} << kFracBits;
inline constexpr Fixed kFixedMax = std::numeric_limits<Fixed>::max();
inline constexpr Fixed kFixedMin = std::numeric_limits<Fixed>::min();

// A matrix element is an int16 in gray-level units (an image pixel is 0..255).
using Elem = std::int16_t;
inline constexpr std::int32_t kElemMax = 32767;
inline constexpr std::int32_t kElemMin = -32768;

constexpr Fixed sat_fixed(std::int64_t v) {
  return v > kFixedMax ? kFixedMax : v < kFixedMin ? kFixedMin : static_cast<Fixed>(v);
}
constexpr Elem sat_elem(std::int32_t v) {
  return static_cast<Elem>(v > kElemMax ? kElemMax : v < kElemMin ? kElemMin : v);
}
constexpr Elem sat_elem64(std::int64_t v) {
  return static_cast<Elem>(v > kElemMax ? kElemMax : v < kElemMin ? kElemMin : v);
}

constexpr Fixed fixed_from_int(std::int32_t v) { return sat_fixed(std::int64_t{v} * kOne); }

// Nearest integer, ties away from zero.
constexpr std::int32_t fixed_round(Fixed v) {
  const std::int64_t half = kOne / 2;
  return v >= 0 ? static_cast<std::int32_t>((std::int64_t{v} + half) >> kFracBits)
                : -static_cast<std::int32_t>((half - std::int64_t{v}) >> kFracBits);
}

constexpr Fixed fixed_add(Fixed a, Fixed b) { return sat_fixed(std::int64_t{a} + b); }
constexpr Fixed fixed_sub(Fixed a, Fixed b) { return sat_fixed(std::int64_t{a} - b); }

// Product rounded to nearest (ties away from zero), saturated.
constexpr Fixed fixed_mul(Fixed a, Fixed b) {
  const std::int64_t p = std::int64_t{a} * b;
  const std::int64_t half = std::int64_t{1} << (kFracBits - 1);
  return sat_fixed(p >= 0 ? (p + half) >> kFracBits : -((half - p) >> kFracBits));
}

// |a| / |b| rounded to nearest, ties away from zero, with the sign applied.
constexpr std::int64_t div_round(std::int64_t a, std::int64_t b) {
  const bool neg = (a < 0) != (b < 0);
  const std::uint64_t ua = a < 0 ? 0 - static_cast<std::uint64_t>(a) : static_cast<std::uint64_t>(a);
  const std::uint64_t ub = b < 0 ? 0 - static_cast<std::uint64_t>(b) : static_cast<std::uint64_t>(b);
  const std::uint64_t q = (2 * ua + ub) / (2 * ub);
  return neg ? -static_cast<std::int64_t>(q) : static_cast<std::int64_t>(q);
}

// Protected division (Open BEAGLE): a divisor of magnitude below 1/256 gives 1.
inline constexpr Fixed kDivTiny = kOne / 256;
constexpr Fixed fixed_div(Fixed a, Fixed b) {
  if (b > -kDivTiny && b < kDivTiny) return kOne;
  return sat_fixed(div_round(std::int64_t{a} * kOne, b));
}

constexpr std::uint32_t fixed_abs(Fixed v) {
  return v < 0 ? 0u - static_cast<std::uint32_t>(v) : static_cast<std::uint32_t>(v);
}

}  // namespace korevo
