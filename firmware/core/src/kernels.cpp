// Image kernels. Each loop is written so that gcc vectorises it on the host and
// keeps it tight on the XScale: fixed trip counts through templates on the mask
// side, replicated borders built once in a padded copy, no branches on pixels
// where a select does.
#include "korevo/core/kernels.hpp"

#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "korevo/core/median_network.hpp"
#include "korevo/core/primitives.hpp"

namespace korevo::kernels {
namespace {

// Copies src into dst with a border of `pad` replicated pixels on every side.
void pad_replicate(const Elem* src, int w, int h, int pad, Elem* dst) {
  const int pw = w + 2 * pad;
  for (int y = -pad; y < h + pad; ++y) {
    const Elem* row = src + std::clamp(y, 0, h - 1) * w;
    Elem* d = dst + (y + pad) * pw;
    for (int x = 0; x < pad; ++x) d[x] = row[0];
    std::copy(row, row + w, d + pad);
    for (int x = 0; x < pad; ++x) d[pad + w + x] = row[w - 1];
  }
}

template <int K, bool IsMax>
void max_min(const Elem* padded, int w, int h, Elem* out, Elem* tmp) {
  const int pw = w + K - 1, ph = h + K - 1;
  for (int r = 0; r < ph; ++r) {  // horizontal pass: ph rows of w
    const Elem* p = padded + r * pw;
    Elem* t = tmp + r * w;
    for (int x = 0; x < w; ++x) {
      Elem m = p[x];
      for (int d = 1; d < K; ++d) m = IsMax ? std::max(m, p[x + d]) : std::min(m, p[x + d]);
      t[x] = m;
    }
  }
  for (int y = 0; y < h; ++y) {  // vertical pass
    const Elem* t = tmp + y * w;
    Elem* o = out + y * w;
    for (int x = 0; x < w; ++x) {
      Elem m = t[x];
      for (int d = 1; d < K; ++d) m = IsMax ? std::max(m, t[x + d * w]) : std::min(m, t[x + d * w]);
      o[x] = m;
    }
  }
}

// floor(sum / n + 1/2), computed as an unsigned division by a constant, which
// compilers turn into a multiply (the XScale has no divide instruction).
template <int K>
void mean(const Elem* padded, int w, int h, Elem* out, std::int32_t* vs) {
  constexpr std::uint32_t n = K * K;
  constexpr std::uint32_t bias = 2 * n * 32768u + n;  // makes the numerator non-negative
  const int pw = w + K - 1;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < pw; ++x) {
      std::int32_t s = 0;
      for (int d = 0; d < K; ++d) s += padded[(y + d) * pw + x];
      vs[x] = s;
    }
    Elem* o = out + y * w;
    for (int x = 0; x < w; ++x) {
      std::int32_t s = 0;
      for (int d = 0; d < K; ++d) s += vs[x + d];
      const std::uint32_t num = static_cast<std::uint32_t>(2 * s) + bias;
      o[x] = static_cast<Elem>(static_cast<std::int32_t>(num / (2 * n)) - 32768);
    }
  }
}

// Standard deviation of the window, rounded to the nearest integer: the r with
// (2r-1)^2 n^2 <= 4 (n S2 - S1^2) < (2r+1)^2 n^2. Searched from the previous
// pixel's r, since neighbouring windows differ little.
template <int K>
void stdv(const Elem* padded, int w, int h, Elem* out, std::int32_t* vs1, std::int64_t* vs2) {
  constexpr std::int64_t n = K * K;
  const int pw = w + K - 1;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < pw; ++x) {
      std::int32_t s1 = 0;
      std::int64_t s2 = 0;
      for (int d = 0; d < K; ++d) {
        const std::int32_t v = padded[(y + d) * pw + x];
        s1 += v;
        s2 += v * v;
      }
      vs1[x] = s1;
      vs2[x] = s2;
    }
    Elem* o = out + y * w;
    std::int64_t r = 0;
    for (int x = 0; x < w; ++x) {
      std::int64_t s1 = 0, s2 = 0;
      for (int d = 0; d < K; ++d) {
        s1 += vs1[x + d];
        s2 += vs2[x + d];
      }
      const std::int64_t q = 4 * (n * s2 - s1 * s1);  // >= 0 by Cauchy-Schwarz
      while (q >= (2 * r + 1) * (2 * r + 1) * n * n) ++r;
      while (r > 0 && q < (2 * r - 1) * (2 * r - 1) * n * n) --r;
      o[x] = static_cast<Elem>(std::min<std::int64_t>(r, kElemMax));
    }
  }
}

template <int K>
struct Median {
  static constexpr auto net = median_net::build<K * K>();

  template <int I>
  static inline void step(Elem* v) {
    constexpr median_net::Step s = net.steps[I];
    if constexpr (s.is_max)
      v[s.dst] = std::max(v[s.a], v[s.b]);
    else
      v[s.dst] = std::min(v[s.a], v[s.b]);
  }
  // All steps, in chunks of 128 (compilers limit the length of one fold).
  template <int Start>
  static inline void steps_from(Elem* v) {
    constexpr int n = net.count - Start < 128 ? net.count - Start : 128;
    [v]<std::size_t... I>(std::index_sequence<I...>) {
      (step<Start + static_cast<int>(I)>(v), ...);
    }(std::make_index_sequence<n>{});
    if constexpr (Start + n < net.count) steps_from<Start + n>(v);
  }

  static void run(const Elem* padded, int w, int h, Elem* out) {
    const int pw = w + K - 1;
    for (int y = 0; y < h; ++y) {
      Elem* o = out + y * w;
      for (int x = 0; x < w; ++x) {
        Elem v[net.values];
        for (int dy = 0; dy < K; ++dy)
          for (int dx = 0; dx < K; ++dx) v[dy * K + dx] = padded[(y + dy) * pw + x + dx];
        steps_from<0>(v);
        o[x] = v[net.out];
      }
    }
  }
};

template <int K>
void convolve_k(const Elem* padded, int w, int h, const std::int8_t* coef, Elem* out) {
  std::int32_t c[K * K];
  for (int i = 0; i < K * K; ++i) c[i] = coef[i];
  const int pw = w + K - 1;
  for (int y = 0; y < h; ++y) {
    Elem* o = out + y * w;
    for (int x = 0; x < w; ++x) {
      std::int32_t s = 0;
      for (int dy = 0; dy < K; ++dy)
        for (int dx = 0; dx < K; ++dx) s += c[dy * K + dx] * padded[(y + dy) * pw + x + dx];
      o[x] = sat_elem((s + 8) >> kMaskCoefShift);
    }
  }
}

template <int K>
void filter_k(Filter f, const Elem* src, int w, int h, Elem* out, FilterScratch& s) {
  pad_replicate(src, w, h, K / 2, s.padded);
  switch (f) {
    case Filter::Max: max_min<K, true>(s.padded, w, h, out, s.tmp16); break;
    case Filter::Min: max_min<K, false>(s.padded, w, h, out, s.tmp16); break;
    case Filter::Mean: mean<K>(s.padded, w, h, out, s.sum32); break;
    case Filter::Median: Median<K>::run(s.padded, w, h, out); break;
    case Filter::Stdv: stdv<K>(s.padded, w, h, out, s.sum32, s.sum64); break;
  }
}

// Nearest integer of p / 65536, ties away from zero.
inline std::int64_t round_q16(std::int64_t p) {
  return p >= 0 ? (p + 32768) >> 16 : -((32768 - p) >> 16);
}

inline Elem div_elem(std::int32_t a, std::int32_t b) {
  if (b == 0) return 1;
  return sat_elem(static_cast<std::int32_t>(div_round(a, b)));
}

}  // namespace

void filter(Filter f, const Elem* src, int w, int h, int side, Elem* out, FilterScratch& s) {
  switch (side) {
    case 3: filter_k<3>(f, src, w, h, out, s); break;
    case 5: filter_k<5>(f, src, w, h, out, s); break;
    default: filter_k<7>(f, src, w, h, out, s); break;
  }
}

void convolve(const Elem* src, int w, int h, const std::int8_t* coef, int side, Elem* out,
              FilterScratch& s) {
  pad_replicate(src, w, h, side / 2, s.padded);
  switch (side) {
    case 3: convolve_k<3>(s.padded, w, h, coef, out); break;
    case 5: convolve_k<5>(s.padded, w, h, coef, out); break;
    default: convolve_k<7>(s.padded, w, h, coef, out); break;
  }
}

void threshold(const Elem* src, int n, Fixed t, Elem* out) {
  // For an integer m, m > t exactly when m > floor(t).
  const std::int32_t ft = t >> kFracBits;
  for (int i = 0; i < n; ++i) out[i] = src[i] > ft ? Elem{255} : Elem{0};
}

void arith_mm(Arith op, const Elem* a, const Elem* b, int n, Elem* out) {
  switch (op) {
    case Arith::Add:
      for (int i = 0; i < n; ++i) out[i] = sat_elem(a[i] + b[i]);
      break;
    case Arith::Sub:
      for (int i = 0; i < n; ++i) out[i] = sat_elem(a[i] - b[i]);
      break;
    case Arith::Mul:
      for (int i = 0; i < n; ++i) out[i] = sat_elem(a[i] * b[i]);
      break;
    case Arith::Div:
      for (int i = 0; i < n; ++i) out[i] = div_elem(a[i], b[i]);
      break;
  }
}

void arith_ms(Arith op, const Elem* m, Fixed s, bool scalar_first, int n, Elem* out) {
  switch (op) {
    case Arith::Add:
    case Arith::Sub: {
      // The scalar joins the matrix as the nearest integer (clamped: beyond
      // +-65536 every result saturates anyway).
      const std::int32_t si = std::clamp(fixed_round(s), -65536, 65536);
      if (op == Arith::Add)
        for (int i = 0; i < n; ++i) out[i] = sat_elem(m[i] + si);
      else if (scalar_first)
        for (int i = 0; i < n; ++i) out[i] = sat_elem(si - m[i]);
      else
        for (int i = 0; i < n; ++i) out[i] = sat_elem(m[i] - si);
      break;
    }
    case Arith::Mul:
      for (int i = 0; i < n; ++i) out[i] = sat_elem64(round_q16(std::int64_t{m[i]} * s));
      break;
    case Arith::Div:
      if (scalar_first) {  // s / m, element by element
        for (int i = 0; i < n; ++i)
          out[i] = m[i] == 0 ? Elem{1} : sat_elem64(div_round(s, std::int64_t{m[i]} * kOne));
      } else if (s > -kDivTiny && s < kDivTiny) {  // protected: a tiny divisor gives 1
        std::fill(out, out + n, Elem{1});
      } else {  // m / s as m * (1 / s): one division, then multiplies
        const Fixed inv = fixed_div(kOne, s);
        for (int i = 0; i < n; ++i) out[i] = sat_elem64(round_q16(std::int64_t{m[i]} * inv));
      }
      break;
  }
}

namespace {
// A row's weighted sum fits in 32 bits at the default image size, which keeps
// the XScale's inner loop free of 64-bit adds.
using RowSum = std::conditional_t<std::int64_t{kMaxWidth} * kMaxWidth * kElemMax < INT32_MAX,
                                  std::int32_t, std::int64_t>;
// Centre of gravity along one axis: weights max(m, 0); -1 at the first
// row/column, +1 at the last; 0 for an empty (all non-positive) matrix.
Fixed normalised_cog(std::int64_t weighted, std::int64_t total, int extent) {
  if (total == 0 || extent <= 1) return 0;
  const std::int64_t span = extent - 1;
  return sat_fixed(div_round((2 * weighted - span * total) * kOne, span * total));
}
}  // namespace

Fixed center_of_gravity_h(const Elem* src, int w, int h) {
  std::int64_t total = 0, weighted = 0;
  for (int y = 0; y < h; ++y) {
    const Elem* row = src + y * w;
    RowSum row_total = 0, row_weighted = 0;
    for (int x = 0; x < w; ++x) {
      const std::int32_t v = std::max<std::int32_t>(row[x], 0);
      row_total += v;
      row_weighted += v * x;
    }
    total += row_total;
    weighted += row_weighted;
  }
  return normalised_cog(weighted, total, w);
}

Fixed center_of_gravity_v(const Elem* src, int w, int h) {
  std::int64_t total = 0, weighted = 0;
  for (int y = 0; y < h; ++y) {
    const Elem* row = src + y * w;
    std::int32_t row_total = 0;
    for (int x = 0; x < w; ++x) row_total += std::max<std::int32_t>(row[x], 0);
    total += row_total;
    weighted += std::int64_t{row_total} * y;
  }
  return normalised_cog(weighted, total, h);
}

Fixed matrix_mean(const Elem* src, int n) {
  std::int64_t s = 0;
  for (int i = 0; i < n; ++i) s += src[i];
  return sat_fixed(div_round(s * kOne, n));
}

void copy_window(const Elem* src, int w, int x0, int y0, int cw, int ch, Elem* out) {
  for (int y = 0; y < ch; ++y) std::copy_n(src + (y0 + y) * w + x0, cw, out + y * cw);
}

}  // namespace korevo::kernels
