#pragma once
// The hand-written AVX2 routes (x86-64 only; each in the *_avx2.cpp file of
// its family), as the portable routes' dispatchers call them, and what their
// files share. Each is the same integers as the portable route it replaces
// (tests/core/test_kernels_reference.cpp holds both to the definition).
#include "common.hpp"

#if defined(KOREVO_AVX2_DISPATCH)
namespace korevo::kernels {

template <typename T>
__attribute__((always_inline, target("avx2"))) inline __m256i load256(const T* p) {
  return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
}

// CONV (convolution_avx2.cpp).
template <int K>
__attribute__((target("avx2"))) void convolve_pairs_avx2(const Elem* padded, int w, int h, const std::int8_t* coef,
                                                         Elem* out);
template <int K>
__attribute__((target("avx2"))) void convolve_bytes_avx2(const Elem* padded, int w, int h, Elem lo,
                                                         const std::int8_t* coef, std::uint8_t* bytes, Elem* out);
// Whether every pair and every mask row keeps convolve_bytes_avx2's 16-bit sums exact.
template <int K>
bool mask_fits_bytes(const std::int8_t* coef);

// MEDIAN (median_avx2.cpp).
template <int K>
__attribute__((target("avx2"))) void median_avx2(const Elem* padded, int w, int h, Elem* out, Elem* columns);
template <int K>
__attribute__((target("avx2"))) void median_avx2_narrow(const Elem* padded, int w, int h, Elem lo, Elem* out,
                                                        std::uint8_t* bytes, std::uint8_t* columns);

// STDV (stdv_avx2.cpp).
template <int K>
__attribute__((target("avx2"))) void stdv_avx2_narrow(const Elem* padded, int w, int h, int largest, Elem* out,
                                                      std::int32_t* vs1, std::uint32_t* vs2);
__attribute__((target("avx2"))) bool two_valued(const Elem* src, int n, Elem lo, Elem hi);
template <int K>
__attribute__((target("avx2"))) void stdv_avx2_two_valued(const Elem* padded, int w, int h, Elem lo, Elem hi, Elem* out,
                                                          std::uint8_t* indicator, std::uint8_t* column_counts);

// Arithmetic (arithmetic_avx2.cpp).
__attribute__((target("avx2"))) void divide_avx2(const Elem* a, const Elem* b, int n, Elem* out);
__attribute__((target("avx2"))) void multiply_fraction_avx2(const Elem* m, std::uint16_t b, bool s_negative, int n,
                                                            Elem* out);

// CoGH's sums (reductions_avx2.cpp).
__attribute__((target("avx2"))) void cog_sums_avx2(const Elem* src, int w, int h, std::int64_t& total,
                                                   std::int64_t& by_column);
// MMEAN's sum of n elements (reductions_avx2.cpp).
__attribute__((target("avx2"))) std::int64_t sum_avx2(const Elem* src, int n);

}  // namespace korevo::kernels
#endif
