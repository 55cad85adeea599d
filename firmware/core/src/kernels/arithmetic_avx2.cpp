// The arithmetic's AVX2 routes (x86-64; declared in avx2.hpp): DIV of a
// matrix by a matrix, MUL by a fraction.
#include "arithmetic.hpp"
#include "avx2.hpp"

#if defined(KOREVO_AVX2_DISPATCH)
namespace korevo::kernels {
// True when every lane's quotient x / d (16-bit unsigned lanes) is below
// 2^k, that is when (x >> k) < d everywhere.
__attribute__((always_inline, target("avx2"))) inline bool quotients_below(__m256i x, __m256i d, int k) {
  const __m256i shifted = _mm256_srl_epi16(x, _mm_cvtsi32_si128(k));
  const __m256i at_least = _mm256_cmpeq_epi16(_mm256_subs_epu16(d, shifted), _mm256_setzero_si256());
  return _mm256_testz_si256(at_least, at_least);
}

// div_elem_by_reciprocal for eight elements: the reciprocals by a gather,
// x * m >> 32 by two 32 x 32 -> 64 multiplies (even and odd lanes), the five
// restoring steps where some lane's divisor is past the table, each lane
// keeping the route its divisor takes. Its time does not depend on the
// quotients: divide_avx2 takes it for blocks whose quotients need more than
// 8 restoring steps.
__attribute__((always_inline, target("avx2"))) inline void divide8_by_reciprocal(const Elem* a, const Elem* b,
                                                                                 Elem* out) {
  const __m256i last = _mm256_set1_epi32(kReciprocalDivisors), one = _mm256_set1_epi32(1);
  const __m256i zero = _mm256_setzero_si256(), all = _mm256_set1_epi32(-1), max = _mm256_set1_epi32(kElemMax);
  const auto* table = reinterpret_cast<const int*>(kReciprocals.m);
  const __m256i av = _mm256_cvtepi16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(a)));
  const __m256i bv = _mm256_cvtepi16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(b)));
  const __m256i x = _mm256_abs_epi32(av), d = _mm256_abs_epi32(bv);
  const __m256i in_table = _mm256_cmpgt_epi32(_mm256_add_epi32(last, one), d);
  const __m256i m = _mm256_i32gather_epi32(table, _mm256_min_epi32(d, last), 4);
  const __m256i even = _mm256_srli_epi64(_mm256_mul_epu32(x, m), 32);
  const __m256i odd = _mm256_mul_epu32(_mm256_srli_epi64(x, 32), _mm256_srli_epi64(m, 32));
  const __m256i q_table = _mm256_blend_epi32(even, odd, 0xAA);
  const __m256i r_table = _mm256_sub_epi32(x, _mm256_mullo_epi32(q_table, d));
  __m256i q = q_table, r = r_table;
  if (_mm256_movemask_epi8(in_table) != -1) {  // some divisor past the table
    __m256i rs = x, qs = zero;
    for (int k = 4; k >= 0; --k) {
      const __m256i t = _mm256_slli_epi32(d, k);
      const __m256i take = _mm256_xor_si256(_mm256_cmpgt_epi32(t, rs), all);  // rs >= t
      rs = _mm256_sub_epi32(rs, _mm256_and_si256(t, take));
      qs = _mm256_or_si256(qs, _mm256_and_si256(_mm256_set1_epi32(1 << k), take));
    }
    q = _mm256_blendv_epi8(qs, q_table, in_table);
    r = _mm256_blendv_epi8(rs, r_table, in_table);
  }
  q = _mm256_sub_epi32(q, _mm256_xor_si256(_mm256_cmpgt_epi32(d, _mm256_add_epi32(r, r)), all));  // 2r >= d
  const __m256i sign = _mm256_xor_si256(_mm256_srai_epi32(av, 31), _mm256_srai_epi32(bv, 31));
  __m256i v = _mm256_min_epi32(_mm256_sub_epi32(_mm256_xor_si256(q, sign), sign), max);
  v = _mm256_blendv_epi8(v, one, _mm256_cmpeq_epi32(bv, zero));
  const __m128i packed = _mm_packs_epi32(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out), packed);
}

// div_elem sixteen elements at a time by restoring division in 16-bit
// lanes: magnitudes x <= 32768 and d, then for each quotient bit k from the
// highest the block needs, r >= d << k takes it (tested as (r >> k) >= d,
// so d << k never matters where it overflows). Quotients of camera-like
// images are small: a block takes 2, 4 or 8 steps, the fewest its largest
// quotient allows; one that needs more takes the reciprocal table instead
// (16 steps cost twice the table's time). A zero divisor divides as 65535
// and gives 1 at the end; the scalar route finishes the tail. Exhaustively
// equal to div_elem over every int16 pair
// (tests/core/test_kernels_reference.cpp).
__attribute__((target("avx2"))) void divide_avx2(const Elem* a, const Elem* b, int n, Elem* out) {
  const __m256i zero = _mm256_setzero_si256();
  const __m256i one = _mm256_set1_epi16(1), max = _mm256_set1_epi16(kElemMax);
  int i = 0;
  for (; i + 16 <= n; i += 16) {
    const __m256i av = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(a + i));
    const __m256i bv = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b + i));
    const __m256i by_zero = _mm256_cmpeq_epi16(bv, zero);
    const __m256i x = _mm256_abs_epi16(av);  // -32768 gives 0x8000: 32768 unsigned
    const __m256i d = _mm256_or_si256(_mm256_abs_epi16(bv), by_zero);
    if (!quotients_below(x, d, 8)) {
      divide8_by_reciprocal(a + i, b + i, out + i);
      divide8_by_reciprocal(a + i + 8, b + i + 8, out + i + 8);
      continue;
    }
    const int steps = quotients_below(x, d, 2) ? 2 : quotients_below(x, d, 4) ? 4 : 8;
    __m256i q = zero, r = x;
    for (int k = steps - 1; k >= 0; --k) {
      const __m128i count = _mm_cvtsi32_si128(k);
      const __m256i take = _mm256_cmpeq_epi16(_mm256_subs_epu16(d, _mm256_srl_epi16(r, count)), zero);
      r = _mm256_sub_epi16(r, _mm256_and_si256(_mm256_sll_epi16(d, count), take));
      q = _mm256_or_si256(q, _mm256_and_si256(_mm256_sll_epi16(one, count), take));
    }
    // Round half away from zero: r < d <= 32768, so 2r fits; 2r >= d adds one.
    const __m256i up = _mm256_cmpeq_epi16(_mm256_subs_epu16(d, _mm256_add_epi16(r, r)), zero);
    q = _mm256_sub_epi16(q, up);  // q <= 32768
    const __m256i negative = _mm256_srai_epi16(_mm256_xor_si256(av, bv), 15);
    const __m256i positive = _mm256_min_epu16(q, max);                              // 32768 saturates
    __m256i v = _mm256_blendv_epi8(positive, _mm256_sub_epi16(zero, q), negative);  // -32768 as 0x8000
    v = _mm256_blendv_epi8(v, one, by_zero);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i), v);
  }
  for (; i < n; ++i) out[i] = static_cast<Elem>(div_elem_by_reciprocal(a[i], b[i]));
}

__attribute__((target("avx2"))) void multiply_fraction_avx2(const Elem* m, std::uint16_t b, bool s_negative, int n,
                                                            Elem* out) {
  const __m256i bv = _mm256_set1_epi16(static_cast<short>(b));
  const __m256i s_sign = _mm256_set1_epi16(static_cast<short>(s_negative ? -1 : 0));
  const __m256i largest = _mm256_set1_epi16(32767);
  int i = 0;
  for (; i + 16 <= n; i += 16) {
    const __m256i v = load256(m + i);
    const __m256i v_sign = _mm256_srai_epi16(v, 15);
    const __m256i a = _mm256_sub_epi16(_mm256_xor_si256(v, v_sign), v_sign);
    const __m256i q = _mm256_add_epi16(_mm256_mulhi_epu16(a, bv), _mm256_srli_epi16(_mm256_mullo_epi16(a, bv), 15));
    const __m256i negative = _mm256_xor_si256(v_sign, s_sign);
    const __m256i positive = _mm256_min_epu16(q, largest);
    const __m256i result = _mm256_blendv_epi8(positive, _mm256_sub_epi16(_mm256_setzero_si256(), q), negative);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i), result);
  }
  for (; i < n; ++i) out[i] = multiply_fraction_elem(m[i], b, s_negative);
}

}  // namespace korevo::kernels
#endif
