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
  ray_right_.resize(static_cast<std::size_t>(g.width) * g.height);
  ray_down_.resize(ray_right_.size());
  for (int v = 0; v < g.height; ++v)
    for (int u = 0; u < g.width; ++u) {
      ray_right_[static_cast<std::size_t>(v) * g.width + u] = (u + 0.5 - g.width / 2.0) / focal_px_;
      ray_down_[static_cast<std::size_t>(v) * g.width + u] = (v + 0.5 - g.height / 2.0) / focal_px_;
    }
}

double PlanarCamera::sample(double x, double y, double footprint_m) const {
  if (std::abs(x) >= floor_half_ || std::abs(y) >= floor_half_) return -1;
  // Level whose texel matches the footprint; linear between two levels.
  const double lod = std::max(0.0, std::log2(std::max(footprint_m * texels_per_m_, 1e-9)));
  const int l0 = std::min(static_cast<int>(lod), static_cast<int>(levels_.size()) - 1);
  const int l1 = std::min(l0 + 1, static_cast<int>(levels_.size()) - 1);
  const double frac = std::min(1.0, lod - l0);
  auto bilinear = [&](int l) {
    const int n = level_size_[l];
    const double scale = n / (2 * floor_half_);
    const double fx = (x + floor_half_) * scale - 0.5, fy = (floor_half_ - y) * scale - 0.5;
    const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
    const double ax = fx - x0, ay = fy - y0;
    auto at = [&](int c, int r) {
      c = std::clamp(c, 0, n - 1);
      r = std::clamp(r, 0, n - 1);
      return static_cast<double>(levels_[l][static_cast<std::size_t>(r) * n + c]);
    };
    return (1 - ay) * ((1 - ax) * at(x0, y0) + ax * at(x0 + 1, y0)) + ay * ((1 - ax) * at(x0, y0 + 1) + ax * at(x0 + 1, y0 + 1));
  };
  const double a = bilinear(l0);
  return l1 == l0 ? a : a + frac * (bilinear(l1) - a);
}

void PlanarCamera::render_gray(const Pose& pose, const ViewSettings& view, std::uint8_t* gray) const {
  const CameraGeometry& g = geometry_;
  const double tilt = g.tilt_deg * M_PI / 180, ct = std::cos(tilt), st = std::sin(tilt);
  const double ch = std::cos(pose.heading), sh = std::sin(pose.heading);
  // World axes of the camera: forward f, left l, up z; optical axis
  // zc = ct f - st z, image down yc = -st f - ct z, image right xc = -l.
  const double camx = pose.x + g.forward_m * ch, camy = pose.y + g.forward_m * sh;
  const double bg = view.background_gray;
  for (std::size_t i = 0; i < ray_right_.size(); ++i) {
    const double r = ray_right_[i], d = ray_down_[i];
    // Ray = r * xc + d * yc + zc, in world coordinates.
    const double fwd = ct - d * st;       // along f
    const double up = -st - d * ct;       // along z
    const double left = -r;               // along l
    double value = bg;
    if (up < -1e-9) {
      const double t = g.height_m / -up;  // the ray's depth along the optical axis
      const double wx = camx + t * (fwd * ch - left * sh);
      const double wy = camy + t * (fwd * sh + left * ch);
      const double range = t * std::sqrt(1 + r * r + d * d);
      // The pixel's footprint on the floor: its size at that range across the
      // view, stretched by the grazing angle along it. The mip level takes
      // their geometric mean: the longer axis alone blurs thin lines that a
      // camera resolves, the shorter alone lets them alias.
      const double across = range / focal_px_;
      const double footprint = across * std::sqrt(std::min(20.0, std::sqrt(1 + r * r + d * d) / -up));
      const double s = sample(wx, wy, footprint);
      value = s < 0 ? bg : s;
      if (view.fog) {
        const double k = std::clamp((view.fog_end_m - t) / (view.fog_end_m - view.fog_start_m), 0.0, 1.0);
        value = k * value + (1 - k) * bg;
      }
    }
    gray[i] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
  }
}

void PlanarCamera::render_yuv420(const Pose& pose, const ViewSettings& view, std::uint8_t* frame) const {
  const int n = geometry_.width * geometry_.height;
  render_gray(pose, view, frame);
  for (int i = 0; i < n; ++i) frame[i] = bt601_luma(frame[i]);
  std::fill(frame + n, frame + yuv420_bytes(geometry_.width, geometry_.height, geometry_.width), std::uint8_t{128});
}

}  // namespace korevo::desktop
