#include <cstdio>
#include <string>
#include <vector>

#include "commands.hpp"
#include "korevo/config/config.hpp"
#include "korevo/eval/eval_session.hpp"
#include "korevo/core/gray_file.hpp"
#include "korevo/files/core_files.hpp"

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
  Error cerr;
  if (!config::load_setup(config_path, profile_path, setup, cerr)) {
    std::fprintf(stderr, "korevo-robot eval: %s\n", cerr.to_string().c_str());
    return 1;
  }
  eval::EvalRequest request{program_path, list_path, std::vector<GrayImage>(images.size()), images};
  for (std::size_t k = 0; k < images.size(); ++k) {
    Error err;
    if (!files::read_gray_file(images[k], setup.robot.camera.width, setup.robot.camera.height, request.frames[k],
                               err)) {
      std::fprintf(stderr, "korevo-robot eval: %s\n", err.to_string().c_str());
      return 1;
    }
  }
  Error err;
  if (!eval::run_eval(setup, request, stdout, err)) {
    std::fprintf(stderr, "korevo-robot eval: %s\n", err.to_string().c_str());
    return 1;
  }
  return 0;
}

}  // namespace korevo::robot
