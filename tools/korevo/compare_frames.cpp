// korevo compare-frames: frames captured on the robot (korevo-robot capture)
// beside frames the twin renders of its world: gray levels of the floor,
// spots and line, noise and blur, and the world settings that would match.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "command_support.hpp"
#include "commands.hpp"
#include "korevo/config/config.hpp"
#include "korevo/core/random.hpp"
#include "korevo/desktop/cameras.hpp"
#include "korevo/desktop/image_file.hpp"
#include "korevo/desktop/run.hpp"

namespace korevo::cli {
namespace {

struct FrameStats {
  double floor = 0, spots = 0, line = 0, line_share = 0;  // gray levels; share of pixels on the line
  double noise = 0;      // sd of the pixel noise, gray levels
  double sharpness = 0;  // strongest edges' gradient over the floor-line contrast
};

FrameStats measure(const std::vector<cv::Mat>& frames) {
  std::vector<std::uint8_t> all;
  for (const cv::Mat& m : frames) all.insert(all.end(), m.datastart, m.dataend);
  std::sort(all.begin(), all.end());
  auto pct = [&](double q) { return static_cast<double>(all[static_cast<std::size_t>(q * static_cast<double>(all.size() - 1))]); };
  FrameStats s;
  s.floor = pct(0.5);
  s.spots = pct(0.10);
  const double dark = (pct(0.01) + s.floor) / 2;
  std::vector<std::uint8_t> line_px;
  for (std::uint8_t v : all)
    if (v < dark) line_px.push_back(v);
  s.line = line_px.empty() ? pct(0.0) : line_px[line_px.size() / 2];
  s.line_share = static_cast<double>(line_px.size()) / static_cast<double>(all.size());
  std::vector<double> residual, edges;
  for (const cv::Mat& m : frames) {
    cv::Mat med, gx, gy, mag;
    cv::medianBlur(m, med, 3);
    cv::Sobel(m, gx, CV_32F, 1, 0);
    cv::Sobel(m, gy, CV_32F, 0, 1);
    cv::magnitude(gx, gy, mag);
    for (int y = 1; y < m.rows - 1; ++y)
      for (int x = 1; x < m.cols - 1; ++x) {
        const float g = mag.at<float>(y, x) / 8;  // Sobel's gain
        edges.push_back(g);
        if (g < 4) residual.push_back(std::abs(double(m.at<std::uint8_t>(y, x)) - med.at<std::uint8_t>(y, x)));
      }
  }
  if (!residual.empty()) {
    std::nth_element(residual.begin(), residual.begin() + static_cast<long>(residual.size() / 2), residual.end());
    s.noise = 1.4826 * residual[residual.size() / 2] * 1.2;  // MAD of the 3x3-median residual, roughly the sd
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

}  // namespace

void add_compare_frames_command(CLI::App& app) {
  struct Options {
    std::string dir, config = config::kDefaultRobotPath, out = "compare-frames-out", background = "black";
    std::uint64_t seed = 1;
    int frames = 20;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "compare-frames", "Set frames captured on the robot (korevo-robot capture) beside frames the twin renders: "
                        "gray levels of floor, spots and line, noise, blur; suggest the world settings that match");
  cmd->add_option("dir", o->dir, "folder of frame-NNN.pgm files (korevo-robot capture --out)")->required();
  cmd->add_option("--frames", o->frames, "frames to render, looking along seeded lines")->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the rendered lines and views")->capture_default_str();
  cmd->add_option("--background", o->background, "outside the floor: gray or black")
      ->check(CLI::IsMember({"gray", "black"}))->capture_default_str();
  cmd->add_option("--config", o->config, "robot description (camera geometry)")->capture_default_str();
  cmd->add_option("--out", o->out, "folder for side-by-side.png (robot frames left, rendered right)")
      ->capture_default_str();
  cmd->callback([o] {
    const config::RobotSetup setup = load_setup_or_throw(o->config, "");
    const desktop::RobotModel robot = desktop::robot_model(setup.robot);
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(o->dir, ec))
      if (e.path().extension() == ".pgm") names.push_back(e.path().string());
    if (ec) throw CommandError(o->dir + ": " + ec.message());
    if (names.empty()) throw CommandError(o->dir + ": no .pgm frames (korevo-robot capture writes frame-NNN.pgm)");
    std::sort(names.begin(), names.end());
    std::vector<cv::Mat> captured, rendered;
    for (const std::string& n : names) {
      desktop::GrayImage g;
      std::string err;
      if (!desktop::load_gray_image(n, robot.camera.width, robot.camera.height, g, err)) throw CommandError(err);
      if (g.width < 3 || g.height < 3) throw CommandError(n + ": smaller than 3x3");
      captured.push_back(cv::Mat(g.height, g.width, CV_8UC1, g.pixels.data()).clone());
    }
    // The twin's view of its own line, from poses a little behind points on
    // it, facing along it (what a line follower sees).
    const desktop::Scenario sn = desktop::make_scenario(o->seed, 0);
    desktop::ViewSettings view;
    view.background_gray =
        o->background == "black" ? sn.world.config.background_gray_black : sn.world.config.background_gray_medium;
    auto camera = desktop::make_view_camera("planar", sn.world, robot.camera);
    const int w = robot.camera.width, h = robot.camera.height;
    std::vector<std::uint8_t> yuv(static_cast<std::size_t>(w) * h * 3 / 2);
    Rng rng = Rng::derive(o->seed, 0xC0FFEE);
    for (int k = 0; k < o->frames; ++k) {
      const double u = (k + 0.5) / o->frames;
      const desktop::Vec2 p = sn.world.line.point(u), d = sn.world.line.derivative(u).normalized();
      const double turn = (static_cast<double>(rng.next() % 1000) / 1000.0 - 0.5) * 0.6;
      const desktop::Pose pose{p.x() - 0.12 * d.x(), p.y() - 0.12 * d.y(), std::atan2(d.y(), d.x()) + turn};
      camera->render_yuv420(pose, view, yuv.data());
      rendered.push_back(cv::Mat(h, w, CV_8UC1, yuv.data()).clone());
    }
    const FrameStats a = measure(captured), b = measure(rendered);
    std::printf("%zu robot frames (%s), %d rendered (planar camera, seed %llu)\n", captured.size(), o->dir.c_str(),
                o->frames, static_cast<unsigned long long>(o->seed));
    std::printf("%-26s %10s %10s\n", "", "robot", "twin");
    std::printf("%-26s %10.1f %10.1f\n", "floor gray (median)", a.floor, b.floor);
    std::printf("%-26s %10.1f %10.1f\n", "spots gray (10th pct)", a.spots, b.spots);
    std::printf("%-26s %10.1f %10.1f\n", "line gray", a.line, b.line);
    std::printf("%-26s %9.1f%% %9.1f%%\n", "line share of pixels", 100 * a.line_share, 100 * b.line_share);
    std::printf("%-26s %10.2f %10.2f\n", "noise sd (gray levels)", a.noise, b.noise);
    std::printf("%-26s %10.3f %10.3f\n", "edge sharpness (/px)", a.sharpness, b.sharpness);
    // Blur: the Gaussian that brings the rendered edges to the robot's.
    double best_sigma = 0, best = std::abs(b.sharpness - a.sharpness);
    for (double sigma = 0.25; sigma <= 3.0; sigma += 0.25) {
      std::vector<cv::Mat> blurred;
      for (const cv::Mat& m : rendered) {
        cv::Mat g;
        cv::GaussianBlur(m, g, cv::Size(0, 0), sigma);
        blurred.push_back(g);
      }
      const double d = std::abs(measure(blurred).sharpness - a.sharpness);
      if (d < best) best = d, best_sigma = sigma;
    }
    const desktop::WorldConfig& wc = sn.world.config;
    auto gray = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 255.0))); };
    std::printf("\nsuggested world settings (desktop::WorldConfig, desktop::NoiseConfig):\n");
    std::printf("  floor_gray = %d            (now %d)\n", gray(wc.floor_gray + a.floor - b.floor), wc.floor_gray);
    std::printf("  spot_gray_min, max = %d, %d  (now %d, %d)\n", gray(wc.spot_gray_min + a.spots - b.spots),
                gray(wc.spot_gray_max + a.spots - b.spots), wc.spot_gray_min, wc.spot_gray_max);
    std::printf("  line_gray = %d             (now %d)\n", gray(wc.line_gray + a.line - b.line), wc.line_gray);
    std::printf("  camera_noise_sd = %.1f       (the twin's frames carry %.1f without noise)\n",
                std::sqrt(std::max(0.0, a.noise * a.noise - b.noise * b.noise)), b.noise);
    if (best_sigma > 0)
      std::printf("  blur: a Gaussian of sigma %.2f px matches the robot's edges (the twin renders without blur)\n",
                  best_sigma);
    else
      std::printf("  blur: the robot's edges are as sharp as the twin's\n");
    make_folder_or_throw(o->out);
    const std::size_t rows = std::min<std::size_t>(6, std::min(captured.size(), rendered.size()));
    std::vector<cv::Mat> lines;
    for (std::size_t k = 0; k < rows; ++k) {
      cv::Mat left, pair;
      cv::resize(captured[k], left, cv::Size(w, h));
      cv::hconcat(left, rendered[k], pair);
      lines.push_back(pair);
    }
    cv::Mat sheet;
    cv::vconcat(lines, sheet);
    const std::string png = o->out + "/side-by-side.png";
    if (!cv::imwrite(png, sheet)) throw CommandError(png + ": cannot write");
    std::printf("wrote %s (robot left, twin right)\n", png.c_str());
  });
}

}  // namespace korevo::cli
