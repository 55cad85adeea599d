#include "korevo/desktop/planar_camera.hpp"

#include <algorithm>
#include <cmath>

#include "korevo/core/yuv420.hpp"

namespace korevo::desktop {

PlanarCamera::PlanarCamera(const World& world, const CameraGeometry& g, double texels_per_m)
    : geometry_(g), floor_half_(world.config.floor_size_m / 2), texels_per_m_(texels_per_m) {
  const GrayImage floor = render_floor(world, texels_per_m);
  std::vector<float> base(floor.pixels.begin(), floor.pixels.end());
  int size = floor.width;
  levels_.push_back(std::move(base));
  level_size_.push_back(size);
  while (size > 1) {  // box-filtered halvings (odd sizes drop the last texel)
    const int half = size / 2;
    const std::vector<float>& prev = levels_.back();
    std::vector<float> next(static_cast<std::size_t>(half) * half);
    for (int r = 0; r < half; ++r)
      for (int c = 0; c < half; ++c)
        next[static_cast<std::size_t>(r) * half + c] =
            0.25f * (prev[(2 * r) * static_cast<std::size_t>(size) + 2 * c] +
                     prev[(2 * r) * static_cast<std::size_t>(size) + 2 * c + 1] +
                     prev[(2 * r + 1) * static_cast<std::size_t>(size) + 2 * c] +
                     prev[(2 * r + 1) * static_cast<std::size_t>(size) + 2 * c + 1]);
    levels_.push_back(std::move(next));
    level_size_.push_back(half);
    size = half;
  }
  focal_px_ = (g.width / 2.0) / std::tan(g.hfov_deg * M_PI / 360);
}

double PlanarCamera::bilinear(int l, double x, double y) const {
  const int n = level_size_[l];
  const double scale = n / (2 * floor_half_);
  const double fx = (x + floor_half_) * scale - 0.5, fy = (floor_half_ - y) * scale - 0.5;
  const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
  const double ax = fx - x0, ay = fy - y0;
  const float* t = levels_[l].data();
  const int c0 = std::clamp(x0, 0, n - 1), c1 = std::clamp(x0 + 1, 0, n - 1);
  const int r0 = std::clamp(y0, 0, n - 1), r1 = std::clamp(y0 + 1, 0, n - 1);
  const double top = (1 - ax) * t[static_cast<std::size_t>(r0) * n + c0] + ax * t[static_cast<std::size_t>(r0) * n + c1];
  const double bottom = (1 - ax) * t[static_cast<std::size_t>(r1) * n + c0] + ax * t[static_cast<std::size_t>(r1) * n + c1];
  return (1 - ay) * top + ay * bottom;
}

double PlanarCamera::sample_levels(double x, double y, int l0, int l1, double frac) const {
  const double a = bilinear(l0, x, y);
  return l1 == l0 || frac <= 0 ? a : a + frac * (bilinear(l1, x, y) - a);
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
  const double bg = view.background_gray;
  const int last_level = static_cast<int>(levels_.size()) - 1;
  for (int v = 0; v < g.height; ++v) {
    std::uint8_t* out = gray + static_cast<std::size_t>(v) * g.width;
    const double d = (v + 0.5 - g.height / 2.0) / focal_px_;
    const double down = st + d * ct;  // minus the ray's vertical component
    if (down <= 1e-9) {                // at or above the horizon
      std::fill(out, out + g.width, static_cast<std::uint8_t>(std::clamp(view.background_gray, 0, 255)));
      continue;
    }
    const double t = g.height_m / down;
    const double fwd = ct - d * st;
    // Footprint at the row's centre: geometric mean of the pixel's size across
    // the view and along it (stretched by the grazing angle, at most 20x).
    const double across = t * std::sqrt(1 + d * d) / focal_px_;
    const double footprint = across * std::sqrt(std::min(20.0, std::sqrt(1 + d * d) / down));
    const double lod = std::max(0.0, std::log2(std::max(footprint * texels_per_m_, 1e-9)));
    const int l0 = std::min(static_cast<int>(lod), last_level);
    const int l1 = std::min(l0 + 1, last_level);
    const double frac = std::min(1.0, lod - l0);
    double k = 1.0;  // fog factor: depth is the same along the row
    if (view.fog) k = std::clamp((view.fog_end_m - t) / (view.fog_end_m - view.fog_start_m), 0.0, 1.0);
    const double x0 = camx + t * fwd * ch, y0 = camy + t * fwd * sh;
    const double dx = t * sh, dy = -t * ch;  // per unit of r (left = -r)
    for (int u = 0; u < g.width; ++u) {
      const double r = (u + 0.5 - g.width / 2.0) / focal_px_;
      const double wx = x0 + r * dx, wy = y0 + r * dy;
      double value = bg;
      if (std::abs(wx) < floor_half_ && std::abs(wy) < floor_half_) value = sample_levels(wx, wy, l0, l1, frac);
      value = k * value + (1 - k) * bg;
      out[u] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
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
