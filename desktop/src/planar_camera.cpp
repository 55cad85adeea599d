#include "korevo/desktop/planar_camera.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "korevo/core/yuv420.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define KOREVO_PLANAR_AVX2 1
#include <immintrin.h>
#else
#define KOREVO_PLANAR_AVX2 0
#endif

namespace korevo::desktop {
namespace {

constexpr int kFrac = 16;  // texel coordinates in 16.16 fixed point

// Nearest integer, ties away from zero (std::lround without the call).
inline std::int32_t round_int(double x) { return static_cast<std::int32_t>(x >= 0 ? x + 0.5 : x - 0.5); }

// The pixel range [lo, hi) where a + b u lies strictly inside (-half, half).
void inside_range(double a, double b, double half, int width, int& lo, int& hi) {
  // Both ends well inside (most rows of a robot on the floor): the roots lie
  // beyond [0, width] by far more than their rounding, so the range is
  // unchanged, as the divisions below would find.
  constexpr double kMargin = 1e-6;  // metres; the divisions' error is below 1e-12
  if (std::abs(a) < half - kMargin && std::abs(a + b * width) < half - kMargin) return;
  if (std::abs(b) < 1e-12) {
    if (std::abs(a) >= half) lo = hi = 0;
    return;
  }
  double u0 = (-half - a) / b, u1 = (half - a) / b;
  if (u0 > u1) std::swap(u0, u1);
  // Pixel u is sampled at u (the centre offset is folded into a).
  lo = std::max(lo, static_cast<int>(std::clamp(std::floor(u0) + 1, 0.0, static_cast<double>(width))));
  hi = std::min(hi, static_cast<int>(std::clamp(std::ceil(u1), 0.0, static_cast<double>(width))));
}

// One row's walk through a mip level: texel coordinates in 16.16 (with the
// border's +1) and their steps, and the fog's blend.
struct RowWalk {
  const std::uint8_t* tex;
  int stride;
  std::int32_t tx, ty, stx, sty;
  std::uint32_t fog_q8, bg_term;
  const std::uint32_t* quads;  // the vector kernel's: the level's taps by fours (Level::quads)
  const std::uint8_t* reach;   // and its uniform reach (Level::reach)
};

// Bilinear as three lerps (gray * 256, then gray * 65536), then the fog, all
// in unsigned 32 bits: value * fog + bg * 65536 * (256 - fog) < 2^32.
void sample_row(RowWalk w, std::uint8_t* out, int n) {
  for (int u = 0; u < n; ++u, w.tx += w.stx, w.ty += w.sty) {
    const int ix = w.tx >> kFrac, iy = w.ty >> kFrac;
    const std::int32_t fx = (w.tx >> 8) & 0xFF, fy = (w.ty >> 8) & 0xFF;
    const std::uint8_t* p = w.tex + static_cast<std::ptrdiff_t>(iy) * w.stride + ix;
    const std::int32_t top = p[0] * 256 + (p[1] - p[0]) * fx;
    const std::int32_t bottom = p[w.stride] * 256 + (p[w.stride + 1] - p[w.stride]) * fx;
    const auto value = static_cast<std::uint32_t>(top * 256 + (bottom - top) * fy);
    out[u] = static_cast<std::uint8_t>((value * w.fog_q8 + w.bg_term + (1u << 23)) >> 24);
  }
}

#if KOREVO_PLANAR_AVX2
// The same arithmetic eight pixels at a time, the four taps of each pixel by
// one gather from the level's quads. Bit-identical to sample_row, which the
// tests check.
__attribute__((target("avx2"))) void sample_row_avx2(RowWalk w, std::uint8_t* out, int n) {
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  __m256i tx = _mm256_add_epi32(_mm256_set1_epi32(w.tx), _mm256_mullo_epi32(lane, _mm256_set1_epi32(w.stx)));
  __m256i ty = _mm256_add_epi32(_mm256_set1_epi32(w.ty), _mm256_mullo_epi32(lane, _mm256_set1_epi32(w.sty)));
  const __m256i step_x = _mm256_set1_epi32(8 * w.stx), step_y = _mm256_set1_epi32(8 * w.sty);
  const __m256i stride = _mm256_set1_epi32(w.stride), byte = _mm256_set1_epi32(0xFF);
  const __m256i fog = _mm256_set1_epi32(static_cast<int>(w.fog_q8));
  const __m256i bias = _mm256_set1_epi32(static_cast<int>(w.bg_term + (1u << 23)));
  const auto* quads = reinterpret_cast<const int*>(w.quads);
  int u = 0;
  for (std::int32_t sx = w.tx, sy = w.ty; u + 8 <= n; u += 8, sx += 8 * w.stx, sy += 8 * w.sty) {
    // Eight pixels whose taps all read one gray: the walk is a segment, so
    // its top-left taps lie within the larger of its ends' offsets across
    // and down of the first, and when that is less than the first's reach
    // every tap reads the first's texel g: value = g * 65536 exactly, and
    // the gather is not needed. (16 x 16 tiles of one gray, tested the same
    // way, let 48% of the benchmark's groups through; the reach lets through
    // every group that keeps its distance from the line and the spots' edges.)
    const int x0 = sx >> kFrac, y0 = sy >> kFrac;
    const int x7 = (sx + 7 * w.stx) >> kFrac, y7 = (sy + 7 * w.sty) >> kFrac;
    const int at0 = y0 * w.stride + x0;
    if (std::max(std::abs(x7 - x0), std::abs(y7 - y0)) < w.reach[at0]) {
      const std::uint32_t value = static_cast<std::uint32_t>(w.tex[at0]) << 16;
      std::memset(out + u, static_cast<int>((value * w.fog_q8 + w.bg_term + (1u << 23)) >> 24), 8);
      tx = _mm256_add_epi32(tx, step_x);
      ty = _mm256_add_epi32(ty, step_y);
      continue;
    }
    const __m256i ix = _mm256_srai_epi32(tx, kFrac), iy = _mm256_srai_epi32(ty, kFrac);
    const __m256i fx = _mm256_and_si256(_mm256_srai_epi32(tx, 8), byte);
    const __m256i fy = _mm256_and_si256(_mm256_srai_epi32(ty, 8), byte);
    const __m256i at = _mm256_add_epi32(_mm256_mullo_epi32(iy, stride), ix);
    const __m256i taps = _mm256_i32gather_epi32(quads, at, 4);
    const __m256i a = _mm256_and_si256(taps, byte), b = _mm256_and_si256(_mm256_srli_epi32(taps, 8), byte);
    const __m256i c = _mm256_and_si256(_mm256_srli_epi32(taps, 16), byte), d = _mm256_srli_epi32(taps, 24);
    const __m256i top = _mm256_add_epi32(_mm256_slli_epi32(a, 8), _mm256_mullo_epi32(_mm256_sub_epi32(b, a), fx));
    const __m256i bottom = _mm256_add_epi32(_mm256_slli_epi32(c, 8), _mm256_mullo_epi32(_mm256_sub_epi32(d, c), fx));
    const __m256i value =
        _mm256_add_epi32(_mm256_slli_epi32(top, 8), _mm256_mullo_epi32(_mm256_sub_epi32(bottom, top), fy));
    const __m256i mixed = _mm256_srli_epi32(_mm256_add_epi32(_mm256_mullo_epi32(value, fog), bias), 24);
    const __m128i words = _mm_packus_epi32(_mm256_castsi256_si128(mixed), _mm256_extracti128_si256(mixed, 1));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out + u), _mm_packus_epi16(words, words));
    tx = _mm256_add_epi32(tx, step_x);
    ty = _mm256_add_epi32(ty, step_y);
  }
  w.tx += u * w.stx;
  w.ty += u * w.sty;
  _mm256_zeroupper();  // GCC leaves it out before this tail call; SSE code follows
  sample_row(w, out + u, n - u);
}
#endif

// In place: each cell's chessboard distance to the nearest 0 cell (capped at
// 255), by the two-pass transform, exact for this metric. Cells off the grid
// are not zeros.
void chessboard_distance(std::vector<std::uint8_t>& d, int side) {
  const auto at = [&](int r, int c) -> std::uint8_t& { return d[static_cast<std::size_t>(r) * side + c]; };
  const auto relax = [](std::uint8_t& cell, int neighbour) {
    if (neighbour + 1 < cell) cell = static_cast<std::uint8_t>(neighbour + 1);
  };
  for (int r = 0; r < side; ++r)
    for (int c = 0; c < side; ++c) {
      std::uint8_t& cell = at(r, c);
      if (c > 0) relax(cell, at(r, c - 1));
      if (r > 0) {
        relax(cell, at(r - 1, c));
        if (c > 0) relax(cell, at(r - 1, c - 1));
        if (c + 1 < side) relax(cell, at(r - 1, c + 1));
      }
    }
  for (int r = side - 1; r >= 0; --r)
    for (int c = side - 1; c >= 0; --c) {
      std::uint8_t& cell = at(r, c);
      if (c + 1 < side) relax(cell, at(r, c + 1));
      if (r + 1 < side) {
        relax(cell, at(r + 1, c));
        if (c + 1 < side) relax(cell, at(r + 1, c + 1));
        if (c > 0) relax(cell, at(r + 1, c - 1));
      }
    }
}

}  // namespace

PlanarCamera::PlanarCamera(const World& world, const CameraGeometry& g, double texels_per_m, Kernel kernel)
    : geometry_(g), floor_half_(world.config.floor_size_m / 2), texels_per_m_(texels_per_m) {
#if KOREVO_PLANAR_AVX2
  avx2_ = kernel == Kernel::Fastest && __builtin_cpu_supports("avx2");
#else
  (void)kernel;
#endif
  if (g.width < 1 || g.height < 1) throw std::invalid_argument("PlanarCamera: empty image");
  const GrayImage floor = render_floor(world, texels_per_m);
  // Level 0 is the floor's bytes as they are; each level above holds the
  // box-filtered mean of four texels of the one below, in float, rounded
  // to bytes for sampling.
  std::vector<float> level;
  int size = floor.width;
  for (;;) {
    Level l;
    l.size = size;
    const int stride = size + 2;
    l.texels.resize(static_cast<std::size_t>(stride) * stride);
    for (int r = -1; r <= size; ++r) {
      const std::size_t from = static_cast<std::size_t>(std::clamp(r, 0, size - 1)) * size;
      std::uint8_t* to = &l.texels[static_cast<std::size_t>(r + 1) * stride];
      if (level.empty())
        std::memcpy(to + 1, &floor.pixels[from], static_cast<std::size_t>(size));
      else
        for (int c = 0; c < size; ++c) to[c + 1] = static_cast<std::uint8_t>(std::lround(level[from + c]));
      to[0] = to[1], to[size + 1] = to[size];  // the border repeats the edge
    }
    if (avx2_) {
      // A sample's top-left tap lies at most at bordered index size, so the
      // last row and column start no quad: there they stay 0, and count as
      // edges for the reach.
      l.quads.assign(static_cast<std::size_t>(stride) * stride, 0);
      l.reach.assign(static_cast<std::size_t>(stride) * stride, 0);
      for (int r = 0; r + 1 < stride; ++r)
        for (int c = 0; c + 1 < stride; ++c) {
          const std::size_t i = static_cast<std::size_t>(r) * stride + c;
          const std::uint8_t* t = &l.texels[i];
          l.quads[i] =
              t[0] | std::uint32_t{t[1]} << 8 | std::uint32_t{t[stride]} << 16 | std::uint32_t{t[stride + 1]} << 24;
          l.reach[i] = t[0] == t[1] && t[0] == t[stride] && t[0] == t[stride + 1] ? 255 : 0;
        }
      chessboard_distance(l.reach, stride);
    }
    levels_.push_back(std::move(l));
    if (size == 1) break;
    const int half = size / 2;  // box-filtered halvings (odd sizes drop the last texel)
    std::vector<float> next(static_cast<std::size_t>(half) * half);
    auto at = [&](std::size_t i) { return level.empty() ? static_cast<float>(floor.pixels[i]) : level[i]; };
    for (int r = 0; r < half; ++r)
      for (int c = 0; c < half; ++c) {
        const std::size_t top = (2 * r) * static_cast<std::size_t>(size) + 2 * c, below = top + size;
        next[static_cast<std::size_t>(r) * half + c] = 0.25f * (at(top) + at(top + 1) + at(below) + at(below + 1));
      }
    level = std::move(next);
    size = half;
  }
  focal_px_ = (g.width / 2.0) / std::tan(g.hfov_deg * M_PI / 360);

  // What depends on the row alone. World axes of the camera: forward f, left
  // l, up z; optical axis zc = ct f - st z, image down yc = -st f - ct z,
  // image right xc = -l. A pixel's ray r xc + d yc + zc meets the floor at
  // depth t = h / (st + d ct), which depends on the row only: along a row the
  // floor point moves linearly in r, and the mip level is taken once, at the
  // row's centre.
  const double tilt = g.tilt_deg * M_PI / 180, ct = std::cos(tilt), st = std::sin(tilt);
  const int last_level = static_cast<int>(levels_.size()) - 1;
  for (int v = 0; v < g.height; ++v) {
    Row row;
    const double d = (v + 0.5 - g.height / 2.0) / focal_px_;
    const double down = st + d * ct;  // minus the ray's vertical component
    if (down > 1e-9) {
      row.depth = g.height_m / down;
      row.forward = ct - d * st;
      // Footprint at the row's centre: geometric mean of the pixel's size
      // across the view and along it (stretched by the grazing angle, at most 20x).
      const double across = row.depth * std::sqrt(1 + d * d) / focal_px_;
      const double footprint = across * std::sqrt(std::min(20.0, std::sqrt(1 + d * d) / down));
      const double lod = std::max(0.0, std::log2(std::max(footprint * texels_per_m_, 1e-9)));
      row.level = std::min(static_cast<int>(lod + 0.5), last_level);  // the nearest level
    }
    rows_.push_back(row);
  }
}

void PlanarCamera::render_gray(const Pose& pose, const ViewSettings& view, std::uint8_t* gray) const {
  const CameraGeometry& g = geometry_;
  const double ch = std::cos(pose.heading), sh = std::sin(pose.heading);
  const double camx = pose.x + g.forward_m * ch, camy = pose.y + g.forward_m * sh;
  const int bg = std::clamp(view.background_gray, 0, 255);
  for (int v = 0; v < g.height; ++v) {
    std::uint8_t* out = gray + static_cast<std::size_t>(v) * g.width;
    const Row& row = rows_[static_cast<std::size_t>(v)];
    if (row.level < 0) {  // at or above the horizon
      std::fill(out, out + g.width, static_cast<std::uint8_t>(bg));
      continue;
    }
    const double t = row.depth, fwd = row.forward;
    const int level = row.level;
    int fog_q8 = 256;  // the scene's share; depth is the same along the row
    if (view.fog)
      fog_q8 = round_int(std::clamp((view.fog_end_m - t) / (view.fog_end_m - view.fog_start_m), 0.0, 1.0) * 256);
    if (fog_q8 == 0) {  // beyond the fog's end: the blend below gives bg exactly
      std::fill(out, out + g.width, static_cast<std::uint8_t>(bg));
      continue;
    }
    // The floor point of pixel u: (ax + bx u, ay + by u).
    const double r0 = (0.5 - g.width / 2.0) / focal_px_, dr = 1 / focal_px_;
    const double x0 = camx + t * fwd * ch, y0 = camy + t * fwd * sh;
    const double dx = t * sh, dy = -t * ch;  // per unit of r (left = -r)
    const double ax = x0 + r0 * dx, bx = dr * dx, ay = y0 + r0 * dy, by = dr * dy;
    int lo = 0, hi = g.width;
    inside_range(ax, bx, floor_half_, g.width, lo, hi);
    inside_range(ay, by, floor_half_, g.width, lo, hi);
    if (lo >= hi) {
      std::fill(out, out + g.width, static_cast<std::uint8_t>(bg));
      continue;
    }
    const Level& lv = levels_[level];
    const int stride = lv.size + 2;
    const double scale = lv.size / (2 * floor_half_);
    // Texel coordinates (with the border's +1), sampled at texel centres.
    const double fx = (ax + floor_half_) * scale + 0.5, fy = (floor_half_ - ay) * scale + 0.5;
    const std::int32_t tx = round_int(((fx + lo * bx * scale) * (1 << kFrac)));
    const std::int32_t ty = round_int(((fy - lo * by * scale) * (1 << kFrac)));
    const std::int32_t stx = round_int((bx * scale * (1 << kFrac)));
    const std::int32_t sty = round_int((-by * scale * (1 << kFrac)));
    // Fog: out = (value * fog + bg * (256 - fog)) / 256, value in gray * 65536.
    const std::uint32_t bg_term = (static_cast<std::uint32_t>(bg) << 16) * static_cast<std::uint32_t>(256 - fog_q8);
    const std::uint8_t bg8 = static_cast<std::uint8_t>(bg);
    std::fill(out, out + lo, bg8);
    std::fill(out + hi, out + g.width, bg8);
    const RowWalk walk{lv.texels.data(), stride,         tx, ty, stx, sty, static_cast<std::uint32_t>(fog_q8), bg_term,
                       lv.quads.data(),  lv.reach.data()};
#if KOREVO_PLANAR_AVX2
    if (avx2_) {
      sample_row_avx2(walk, out + lo, hi - lo);
      continue;
    }
#endif
    sample_row(walk, out + lo, hi - lo);
  }
}

void PlanarCamera::render_yuv420(const Pose& pose, const ViewSettings& view, std::uint8_t* frame) {
  render_gray(pose, view, frame);
  gray_to_yuv420(frame, geometry_.width, geometry_.height);
}

}  // namespace korevo::desktop
