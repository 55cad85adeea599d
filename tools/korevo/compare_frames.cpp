// korevo compare-frames: frames captured on the robot (korevo-robot capture)
// beside frames the twin renders of its world: gray levels of the floor,
// spots and line, noise and blur, and the world settings that would match.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <opencv2/imgproc.hpp>

#include "command_support.hpp"
#include "commands.hpp"
#include "korevo/desktop/frame_comparison.hpp"
#include "korevo/desktop/image_file.hpp"
#include "korevo/desktop/run.hpp"

namespace korevo::cli {

void add_compare_frames_command(CLI::App& app) {
  struct Options {
    std::string dir, config = config::kDefaultRobotPath, out = "compare-frames-out", write_world;
    WorldOptions world;
    std::uint64_t seed = 1;
    int frames = 20;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("compare-frames",
                         "Set frames captured on the robot (korevo-robot capture) beside frames the twin renders: "
                         "gray levels of floor, spots and line, noise, blur; suggest the world settings that match");
  cmd->add_option("dir", o->dir, "folder of frame-NNN.pgm files (korevo-robot capture --out)")->required();
  cmd->add_option("--frames", o->frames, "frames to render, looking along a seeded line")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the rendered line and views")->capture_default_str();
  o->world.declare(cmd, "black");
  cmd->add_option("--config", o->config, "robot description (camera geometry)")->capture_default_str();
  cmd->add_option("--out", o->out, "folder for side-by-side.png (robot frames left, rendered right)")
      ->capture_default_str();
  cmd->add_option("--write-world", o->write_world,
                  "write the suggested settings into this world file: --world's text with the fitted keys' lines "
                  "replaced (or the built-in world's settings); read back before it replaces anything");
  cmd->callback([o] {
    const config::RobotSetup setup = load_setup_or_throw(o->config, "");
    const desktop::Twin twin = o->world.twin(setup.robot);
    const desktop::RobotModel& robot = twin.robot();
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(o->dir, ec))
      if (e.path().extension() == ".pgm") names.push_back(e.path().string());
    if (ec) throw CommandError(o->dir + ": " + ec.message());
    if (names.empty()) throw CommandError(o->dir + ": no .pgm frames (korevo-robot capture writes frame-NNN.pgm)");
    std::sort(names.begin(), names.end());
    std::vector<desktop::GrayImage> captured;
    for (const std::string& n : names) {
      desktop::GrayImage g;
      Error err;
      if (!desktop::load_gray_image(n, robot.camera.width, robot.camera.height, g, err))
        throw CommandError(err.to_string());
      if (g.width < 3 || g.height < 3) throw CommandError(n + ": smaller than 3x3");
      captured.push_back(std::move(g));
    }
    const desktop::Scenario sn = twin.scenario(o->seed, 0);
    auto camera = twin.camera(sn.world);
    const std::vector<desktop::GrayImage> rendered =
        desktop::render_line_views(sn.world, *camera, twin.view(), o->frames, o->seed);
    const desktop::FrameComparison c = desktop::compare_frames(captured, rendered, sn.world.config);
    const desktop::FrameStats &a = c.robot, &b = c.twin;
    std::printf("%zu robot frames (%s), %d rendered (planar camera, seed %llu)\n", captured.size(), o->dir.c_str(),
                o->frames, static_cast<unsigned long long>(o->seed));
    std::printf("%-26s %10s %10s\n", "", "robot", "twin");
    std::printf("%-26s %10.1f %10.1f\n", "floor gray (median)", a.floor, b.floor);
    std::printf("%-26s %10.1f %10.1f\n", "spots gray (10th pct)", a.spots, b.spots);
    std::printf("%-26s %10.1f %10.1f\n", "line gray", a.line, b.line);
    std::printf("%-26s %9.1f%% %9.1f%%\n", "line share of pixels", 100 * a.line_share, 100 * b.line_share);
    std::printf("%-26s %10.2f %10.2f\n", "noise sd (gray levels)", a.noise, b.noise);
    std::printf("%-26s %10.3f %10.3f\n", "edge sharpness (/px)", a.sharpness, b.sharpness);
    const desktop::WorldConfig& wc = sn.world.config;
    std::printf("\nsuggested world settings (the world file's keys):\n");
    std::printf("  floor.gray = %d            (now %d)\n", c.floor_gray, wc.floor_gray);
    std::printf("  spots.gray_min, gray_max = %d, %d  (now %d, %d)\n", c.spot_gray_min, c.spot_gray_max,
                wc.spot_gray_min, wc.spot_gray_max);
    std::printf("  line.gray = %d             (now %d)\n", c.line_gray, wc.line_gray);
    std::printf("  camera.noise_sd = %.1f       (the twin's frames carry %.1f without noise)\n", c.camera_noise_sd,
                b.noise);
    if (c.blur_sigma > 0)
      std::printf("  blur: a Gaussian of sigma %.2f px matches the robot's edges (the twin renders without blur)\n",
                  c.blur_sigma);
    else
      std::printf("  blur: the robot's edges are as sharp as the twin's\n");
    if (!o->write_world.empty()) {
      const std::string base = o->world.file.empty()
                                   ? desktop::format_world(twin.world())
                                   : read_file_or_throw(o->world.file, config::kMaxConfigBytes, "a world file");
      write_checked_or_throw(o->write_world, desktop::with_frame_fit(base, c, o->dir),
                             [](const std::string& file, Error& why) {
                               desktop::WorldConfig back;
                               return desktop::load_world(file, back, why);
                             });
      desktop::WorldConfig written;
      Error err;
      desktop::load_world(o->write_world, written, err);
      std::printf("wrote %s (world %s): use it with --world\n", o->write_world.c_str(),
                  desktop::world_hash(written).c_str());
    }
    make_folder_or_throw(o->out);
    const int w = robot.camera.width, h = robot.camera.height;
    const std::size_t rows = std::min<std::size_t>(6, std::min(captured.size(), rendered.size()));
    std::vector<cv::Mat> lines;
    for (std::size_t k = 0; k < rows; ++k) {
      cv::Mat left, pair;
      cv::resize(cv::Mat(captured[k].height, captured[k].width, CV_8UC1, captured[k].pixels.data()), left,
                 cv::Size(w, h));
      cv::hconcat(left, cv::Mat(h, w, CV_8UC1, const_cast<std::uint8_t*>(rendered[k].pixels.data())), pair);
      lines.push_back(pair);
    }
    cv::Mat sheet;
    cv::vconcat(lines, sheet);
    const std::string png = o->out + "/side-by-side.png";
    const GrayImage sheet_image{sheet.cols, sheet.rows, std::vector<std::uint8_t>(sheet.datastart, sheet.dataend)};
    Error err;
    if (!desktop::save_gray_png(png, sheet_image, err)) throw CommandError(err.to_string());
    std::printf("wrote %s (robot left, twin right)\n", png.c_str());
  });
}

}  // namespace korevo::cli
