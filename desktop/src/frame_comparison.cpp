#include "korevo/desktop/frame_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "korevo/core/random.hpp"
#include "korevo/desktop/toml_patch.hpp"

namespace korevo::desktop {
namespace {

cv::Mat as_mat(const GrayImage& g) {
  return cv::Mat(g.height, g.width, CV_8UC1, const_cast<std::uint8_t*>(g.pixels.data()));
}

}  // namespace

FrameStats measure_frames(const std::vector<GrayImage>& frames) {
  FrameStats s;
  std::vector<std::uint8_t> all;
  for (const GrayImage& g : frames) {
    const std::size_t lower = static_cast<std::size_t>(g.height / 2) * g.width;
    all.insert(all.end(), g.pixels.begin() + static_cast<std::ptrdiff_t>(lower), g.pixels.end());
  }
  if (all.empty()) return s;
  std::sort(all.begin(), all.end());
  auto pct = [&](double q) {
    return static_cast<double>(all[static_cast<std::size_t>(q * static_cast<double>(all.size() - 1))]);
  };
  s.floor = pct(0.5);
  s.spots = pct(0.10);
  const double dark = (pct(0.01) + s.floor) / 2;
  const auto end = std::lower_bound(all.begin(), all.end(), static_cast<std::uint8_t>(std::ceil(dark)));
  const std::size_t dark_count = static_cast<std::size_t>(end - all.begin());
  s.line = dark_count ? all[dark_count / 2] : pct(0.0);
  s.line_share = static_cast<double>(dark_count) / static_cast<double>(all.size());
  std::vector<double> residual, edges;
  for (const GrayImage& g : frames) {
    if (g.width < 3 || g.height < 6) continue;
    const cv::Mat m = as_mat(g).rowRange(g.height / 2, g.height);
    cv::Mat med, gx, gy, mag;
    cv::medianBlur(m, med, 3);
    cv::Sobel(m, gx, CV_32F, 1, 0);
    cv::Sobel(m, gy, CV_32F, 0, 1);
    cv::magnitude(gx, gy, mag);
    for (int y = 1; y < m.rows - 1; ++y)
      for (int x = 1; x < m.cols - 1; ++x) {
        const double grad = mag.at<float>(y, x) / 8.0;  // Sobel's gain
        edges.push_back(grad);
        if (grad < 4) residual.push_back(std::abs(double(m.at<std::uint8_t>(y, x)) - med.at<std::uint8_t>(y, x)));
      }
  }
  if (!residual.empty()) {
    std::nth_element(residual.begin(), residual.begin() + static_cast<long>(residual.size() / 2), residual.end());
    // The MAD of the residual from a 3x3 median, scaled to a Gaussian's sd
    // (1.4826) and for the median's own share of the noise (about 1.2).
    s.noise = 1.4826 * residual[residual.size() / 2] * 1.2;
  }
  if (!edges.empty()) {
    std::sort(edges.begin(), edges.end());
    const std::size_t top = edges.size() - std::max<std::size_t>(1, edges.size() / 100);
    double sum = 0;
    for (std::size_t i = top; i < edges.size(); ++i) sum += edges[i];
    s.sharpness = sum / static_cast<double>(edges.size() - top) / std::max(1.0, s.floor - s.line);
  }
  return s;
}

FrameComparison compare_frames(const std::vector<GrayImage>& robot, const std::vector<GrayImage>& twin,
                               const WorldConfig& wc) {
  FrameComparison c;
  c.robot = measure_frames(robot);
  c.twin = measure_frames(twin);
  auto gray = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 255.0))); };
  c.floor_gray = gray(wc.floor_gray + c.robot.floor - c.twin.floor);
  c.spot_gray_min = gray(wc.spot_gray_min + c.robot.spots - c.twin.spots);
  c.spot_gray_max = gray(wc.spot_gray_max + c.robot.spots - c.twin.spots);
  c.line_gray = gray(wc.line_gray + c.robot.line - c.twin.line);
  c.camera_noise_sd = std::sqrt(std::max(0.0, c.robot.noise * c.robot.noise - c.twin.noise * c.twin.noise));
  // Blur: the Gaussian that brings the twin's edges to the robot's.
  double best = std::abs(c.twin.sharpness - c.robot.sharpness);
  for (double sigma = 0.25; sigma <= 3.0; sigma += 0.25) {
    std::vector<GrayImage> blurred;
    for (const GrayImage& g : twin) {
      GrayImage b = g;
      cv::Mat out = as_mat(b);
      cv::GaussianBlur(as_mat(g), out, cv::Size(0, 0), sigma);
      blurred.push_back(std::move(b));
    }
    const double d = std::abs(measure_frames(blurred).sharpness - c.robot.sharpness);
    if (d < best) best = d, c.blur_sigma = sigma;
  }
  return c;
}

std::vector<GrayImage> render_line_views(const World& world, ViewCamera& camera, const ViewSettings& view, int count,
                                         std::uint64_t seed) {
  const CameraGeometry& g = camera.geometry();
  std::vector<std::uint8_t> yuv(static_cast<std::size_t>(g.width) * g.height * 3 / 2);
  std::vector<GrayImage> out;
  Rng rng = Rng::derive(seed, 0xC0FFEE);
  for (int k = 0; k < count; ++k) {
    const double u = (k + 0.5) / count;
    const Vec2 p = world.line.point(u), d = world.line.derivative(u).normalized();
    const double turn = (static_cast<double>(rng.next() % 1000) / 1000.0 - 0.5) * 0.6;
    const Pose pose{p.x() - 0.12 * d.x(), p.y() - 0.12 * d.y(), std::atan2(d.y(), d.x()) + turn};
    camera.render_yuv420(pose, view, yuv.data());
    out.push_back(
        GrayImage{g.width, g.height, std::vector<std::uint8_t>(yuv.begin(), yuv.begin() + g.width * g.height)});
  }
  return out;
}

std::string with_frame_fit(const std::string& world_text, const FrameComparison& fit, const std::string& source) {
  char noise[32];
  std::snprintf(noise, sizeof noise, "%.1f", fit.camera_noise_sd);
  return with_toml_values(world_text,
                          {{"floor", "gray", std::to_string(fit.floor_gray)},
                           {"spots", "gray_min", std::to_string(fit.spot_gray_min)},
                           {"spots", "gray_max", std::to_string(fit.spot_gray_max)},
                           {"line", "gray", std::to_string(fit.line_gray)},
                           {"camera", "noise_sd", noise}},
                          "fitted by korevo compare-frames from " + source);
}

}  // namespace korevo::desktop
