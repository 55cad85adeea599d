// Q16.16 and int16 arithmetic: rounding, saturation, protected division.
#include <gtest/gtest.h>

#include "korevo/core/fixed.hpp"
#include "korevo/core/kernels.hpp"

namespace korevo {

TEST(Fixed, AddSubSaturate) {
  EXPECT_EQ(fixed_add(kOne, kOne), 2 * kOne);
  EXPECT_EQ(fixed_add(kFixedMax, 1), kFixedMax);
  EXPECT_EQ(fixed_sub(kFixedMin, 1), kFixedMin);
  EXPECT_EQ(fixed_sub(0, kFixedMin), kFixedMax);
}

TEST(Fixed, MultiplyRoundsToNearestAndSaturates) {
  EXPECT_EQ(fixed_mul(kOne / 2, 3 * kOne), 3 * kOne / 2);
  EXPECT_EQ(fixed_mul(1, kOne / 2), 1);  // 0.5 raw rounds away from zero
  EXPECT_EQ(fixed_mul(-1, kOne / 2), -1);
  EXPECT_EQ(fixed_mul(1, kOne / 2 - 1), 0);
  EXPECT_EQ(fixed_mul(200 * kOne, 200 * kOne), kFixedMax);
  EXPECT_EQ(fixed_mul(-200 * kOne, 200 * kOne), kFixedMin);
  EXPECT_EQ(fixed_mul(kFixedMin, kFixedMin), kFixedMax);
}

TEST(Fixed, DivisionIsProtectedAndRounded) {
  EXPECT_EQ(fixed_div(kOne, 0), kOne);
  EXPECT_EQ(fixed_div(5 * kOne, kDivTiny - 1), kOne);
  EXPECT_EQ(fixed_div(5 * kOne, -(kDivTiny - 1)), kOne);
  EXPECT_EQ(fixed_div(kOne, 3 * kOne), 21845);  // 0.33333 -> 21845.33
  EXPECT_EQ(fixed_div(2 * kOne, 3 * kOne), 43691);
  EXPECT_EQ(fixed_div(-2 * kOne, 3 * kOne), -43691);
  EXPECT_EQ(fixed_div(kFixedMax, kDivTiny), kFixedMax);
  EXPECT_EQ(fixed_div(kFixedMin, -kDivTiny), kFixedMax);
}

TEST(Fixed, RoundingToInteger) {
  EXPECT_EQ(fixed_round(kOne / 2), 1);
  EXPECT_EQ(fixed_round(-kOne / 2), -1);
  EXPECT_EQ(fixed_round(kOne / 2 - 1), 0);
  EXPECT_EQ(fixed_round(kFixedMax), 32768);
  EXPECT_EQ(fixed_round(kFixedMin), -32768);
}

TEST(Fixed, ElementSaturation) {
  EXPECT_EQ(sat_elem(40000), 32767);
  EXPECT_EQ(sat_elem(-40000), -32768);
  EXPECT_EQ(sat_elem64(std::int64_t{1} << 40), 32767);
}

TEST(Fixed, MaskSideMapping) {
  // floor(3 |s|) mod 3 -> 3, 5, 7.
  EXPECT_EQ(kernels::mask_side_from_scalar(0), 3);
  EXPECT_EQ(kernels::mask_side_from_scalar(kOne / 3 - 1), 3);
  EXPECT_EQ(kernels::mask_side_from_scalar(kOne / 3 + 1), 5);
  EXPECT_EQ(kernels::mask_side_from_scalar(-kOne / 2), 5);
  EXPECT_EQ(kernels::mask_side_from_scalar(kOne * 9 / 10), 7);
  EXPECT_EQ(kernels::mask_side_from_scalar(kOne), 3);
  EXPECT_EQ(kernels::mask_side_from_scalar(kFixedMin), 3);  // |min| does not overflow
}

}  // namespace korevo
