#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "korevo/config/config.hpp"
#include "korevo/core/eval_report.hpp"
#include "korevo/core/gray_file.hpp"
#include "korevo/core/interpreter.hpp"
#include "korevo/core/program_text.hpp"

namespace korevo::robot {

const char* const kEvalUsage =
    "usage: korevo-robot eval PROGRAM --image FILE [--config FILE] [--profile FILE]\n"
    "       korevo-robot eval --list PROGRAMS --image FILE [--image FILE ...] [--config FILE] [--profile FILE]\n"
    "Evaluates a program (or every line of a program list) on gray images: binary\n"
    "PGM, or raw .yuv YUV420 frames of the camera's size.\n"
    "  --config FILE   robot description (default: configs/korebot.toml)\n"
    "  --profile FILE  cost profile (default: the one the description names)\n";

int eval_command(int argc, char** argv) {
  std::string program_path, list_path, config_path = config::kDefaultRobotPath, profile_path;
  std::vector<std::string> images;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "korevo-robot eval: %s needs a value\n", a.c_str());
        return false;
      }
      out = argv[++i];
      return true;
    };
    std::string v;
    if (a == "--help" || a == "-h") {
      std::fputs(kEvalUsage, stdout);
      return 0;
    }
    if (a == "--image") {
      if (!value(v)) return 2;
      images.push_back(v);
    } else if (a == "--config") {
      if (!value(config_path)) return 2;
    } else if (a == "--profile") {
      if (!value(profile_path)) return 2;
    } else if (a == "--list") {
      if (!value(list_path)) return 2;
    } else if (!a.empty() && a[0] != '-' && program_path.empty()) {
      program_path = a;
    } else {
      std::fprintf(stderr, "korevo-robot eval: unexpected argument '%s' (try --help)\n", a.c_str());
      return 2;
    }
  }
  if (images.empty() || program_path.empty() == list_path.empty()) {
    std::fprintf(stderr, "korevo-robot eval: give one PROGRAM (or --list FILE) and --image FILE (try --help)\n");
    return 2;
  }

  config::RobotSetup setup;
  config::ConfigError cerr;
  if (!config::load_setup(config_path, profile_path, setup, cerr)) {
    std::fprintf(stderr, "korevo-robot eval: %s\n", cerr.message.c_str());
    return 1;
  }
  std::vector<GrayImage> frames(images.size());
  for (std::size_t k = 0; k < images.size(); ++k) {
    std::string err;
    if (!read_gray_file(images[k], setup.robot.camera.width, setup.robot.camera.height, frames[k], err)) {
      std::fprintf(stderr, "korevo-robot eval: %s\n", err.c_str());
      return 1;
    }
  }
  auto interp = std::make_unique<Interpreter>(setup.profile);
  auto program = std::make_unique<Program>();
  auto set_frame = [&](const GrayImage& g, const std::string& name) {
    if (interp->set_image(g.pixels.data(), g.width, g.height, g.width)) return true;
    std::fprintf(stderr, "korevo-robot eval: %s: image %dx%d exceeds the interpreter's %dx%d\n", name.c_str(), g.width,
                 g.height, kMaxWidth, kMaxHeight);
    return false;
  };

  if (!program_path.empty()) {
    LoadError err;
    if (!load_program_file(program_path, *program, err)) {
      std::fprintf(stderr, "korevo-robot eval: %s\n", err.to_string(program_path).c_str());
      return 1;
    }
    if (!set_frame(frames[0], images[0])) return 1;
    const EvalResult r = interp->run(*program);
    const DriveCommand c = drive_command(r.omega, r.v, setup.robot.drive_limits());
    std::fputs(format_eval_report(r, c, interp->image_cycles(), setup.profile).c_str(), stdout);
    return r.ok ? 0 : 1;
  }

  std::ifstream list(list_path);
  if (!list) {
    std::fprintf(stderr, "korevo-robot eval: %s: cannot open\n", list_path.c_str());
    return 1;
  }
  std::string line;
  int index = 0, line_no = 0;
  while (std::getline(list, line)) {
    ++line_no;
    if (is_list_filler(line)) continue;
    LoadError err;
    if (!parse_expression(line, *program, err)) {
      err.line = line_no;
      std::fprintf(stderr, "korevo-robot eval: %s\n", err.to_string(list_path).c_str());
      return 1;
    }
    for (std::size_t k = 0; k < frames.size(); ++k) {
      if (!set_frame(frames[k], images[k])) return 1;
      std::fputs(format_eval_line(index, static_cast<int>(k), interp->run(*program)).c_str(), stdout);
    }
    ++index;
  }
  return 0;
}

}  // namespace korevo::robot
