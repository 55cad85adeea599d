#include "korevo/desktop/planar_camera.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "korevo/core/yuv420.hpp"

namespace korevo::desktop {
namespace {

constexpr int kFrac = 16;  // texel coordinates in 16.16 fixed point

// The pixel range [lo, hi) where a + b u lies strictly inside (-half, half).
void inside_range(double a, double b, double half, int width, int& lo, int& hi) {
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

}  // namespace

PlanarCamera::PlanarCamera(const World& world, const CameraGeometry& g, double texels_per_m)
    : geometry_(g), floor_half_(world.config.floor_size_m / 2), texels_per_m_(texels_per_m) {
  if (g.width < 1 || g.height < 1) throw std::invalid_argument("PlanarCamera: empty image");
  const GrayImage floor = render_floor(world, texels_per_m);
  std::vector<float> level(floor.pixels.begin(), floor.pixels.end());
  int size = floor.width;
  for (;;) {
    Level l;
    l.size = size;
    const int stride = size + 2;
    l.texels.resize(static_cast<std::size_t>(stride) * stride);
    for (int r = -1; r <= size; ++r)
      for (int c = -1; c <= size; ++c) {
        const int rr = std::clamp(r, 0, size - 1), cc = std::clamp(c, 0, size - 1);
        l.texels[static_cast<std::size_t>(r + 1) * stride + c + 1] =
            static_cast<std::uint8_t>(std::lround(level[static_cast<std::size_t>(rr) * size + cc]));
      }
    levels_.push_back(std::move(l));
    if (size == 1) break;
    const int half = size / 2;  // box-filtered halvings (odd sizes drop the last texel)
    std::vector<float> next(static_cast<std::size_t>(half) * half);
    for (int r = 0; r < half; ++r)
      for (int c = 0; c < half; ++c)
        next[static_cast<std::size_t>(r) * half + c] =
            0.25f * (level[(2 * r) * static_cast<std::size_t>(size) + 2 * c] +
                     level[(2 * r) * static_cast<std::size_t>(size) + 2 * c + 1] +
                     level[(2 * r + 1) * static_cast<std::size_t>(size) + 2 * c] +
                     level[(2 * r + 1) * static_cast<std::size_t>(size) + 2 * c + 1]);
    level = std::move(next);
    size = half;
  }
  focal_px_ = (g.width / 2.0) / std::tan(g.hfov_deg * M_PI / 360);
}

void PlanarCamera::render_gray(const Pose& pose, const ViewSettings& view, std::uint8_t* gray) const {
  const CameraGeometry& g = geometry_;
  const double tilt = g.tilt_deg * M_PI / 180, ct = std::cos(tilt), st = std::sin(tilt);
  const double ch = std::cos(pose.heading), sh = std::sin(pose.heading);
  // World axes of the camera: forward f, left l, up z; optical axis
  // zc = ct f - st z, image down yc = -st f - ct z, image right xc = -l. A
  // pixel's ray r xc + d yc + zc meets the floor at depth t = h / (st + d ct),
  // which depends on the row only: along a row the floor point moves linearly
  // in r, and the mip level is taken once, at the row's centre.
  const double camx = pose.x + g.forward_m * ch, camy = pose.y + g.forward_m * sh;
  const int bg = std::clamp(view.background_gray, 0, 255);
  const int last_level = static_cast<int>(levels_.size()) - 1;
  for (int v = 0; v < g.height; ++v) {
    std::uint8_t* out = gray + static_cast<std::size_t>(v) * g.width;
    const double d = (v + 0.5 - g.height / 2.0) / focal_px_;
    const double down = st + d * ct;  // minus the ray's vertical component
    if (down <= 1e-9) {                // at or above the horizon
      std::fill(out, out + g.width, static_cast<std::uint8_t>(bg));
      continue;
    }
    const double t = g.height_m / down;
    const double fwd = ct - d * st;
    // Footprint at the row's centre: geometric mean of the pixel's size across
    // the view and along it (stretched by the grazing angle, at most 20x).
    const double across = t * std::sqrt(1 + d * d) / focal_px_;
    const double footprint = across * std::sqrt(std::min(20.0, std::sqrt(1 + d * d) / down));
    const double lod = std::max(0.0, std::log2(std::max(footprint * texels_per_m_, 1e-9)));
    const int level = std::min(static_cast<int>(lod + 0.5), last_level);  // the nearest level
    int fog_q8 = 256;  // the scene's share; depth is the same along the row
    if (view.fog)
      fog_q8 = static_cast<int>(
          std::lround(std::clamp((view.fog_end_m - t) / (view.fog_end_m - view.fog_start_m), 0.0, 1.0) * 256));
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
    std::int32_t tx = static_cast<std::int32_t>(std::llround((fx + lo * bx * scale) * (1 << kFrac)));
    std::int32_t ty = static_cast<std::int32_t>(std::llround((fy - lo * by * scale) * (1 << kFrac)));
    const std::int32_t stx = static_cast<std::int32_t>(std::llround(bx * scale * (1 << kFrac)));
    const std::int32_t sty = static_cast<std::int32_t>(std::llround(-by * scale * (1 << kFrac)));
    const std::uint8_t* tex = lv.texels.data();
    // Fog: out = (value * fog + bg * (256 - fog)) / 256, value in gray * 65536.
    const std::uint64_t bg_term = (static_cast<std::uint64_t>(bg) << 16) * static_cast<std::uint32_t>(256 - fog_q8);
    const std::uint8_t bg8 = static_cast<std::uint8_t>(bg);
    std::fill(out, out + lo, bg8);
    std::fill(out + hi, out + g.width, bg8);
    for (int u = lo; u < hi; ++u, tx += stx, ty += sty) {
      const int ix = tx >> kFrac, iy = ty >> kFrac;
      const std::int32_t wx = (tx >> 8) & 0xFF, wy = (ty >> 8) & 0xFF;
      const std::uint8_t* p = tex + static_cast<std::ptrdiff_t>(iy) * stride + ix;
      // Bilinear as three lerps, in gray * 256 then gray * 65536.
      const std::int32_t top = p[0] * 256 + (p[1] - p[0]) * wx;
      const std::int32_t bottom = p[stride] * 256 + (p[stride + 1] - p[stride]) * wx;
      const auto value = static_cast<std::uint32_t>(top * 256 + (bottom - top) * wy);
      const std::uint64_t mixed = static_cast<std::uint64_t>(value) * static_cast<std::uint32_t>(fog_q8) + bg_term;
      out[u] = static_cast<std::uint8_t>((mixed + (1u << 23)) >> 24);
    }
  }
}

void PlanarCamera::render_yuv420(const Pose& pose, const ViewSettings& view, std::uint8_t* frame) {
  const int n = geometry_.width * geometry_.height;
  render_gray(pose, view, frame);
  for (int i = 0; i < n; ++i) frame[i] = bt601_luma(frame[i]);
  std::fill(frame + n, frame + yuv420_bytes(geometry_.width, geometry_.height, geometry_.width), std::uint8_t{128});
}

}  // namespace korevo::desktop
