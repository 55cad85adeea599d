// korevo eval: one evaluation of a program on an image, as the robot does it.
#include <cstdio>
#include <fstream>
#include <memory>
#include <vector>

#include "commands.hpp"
#include "korevo/config/config.hpp"
#include "korevo/core/eval_report.hpp"
#include "korevo/core/interpreter.hpp"
#include "korevo/core/program_text.hpp"
#include "korevo/desktop/image_file.hpp"

namespace korevo::cli {
namespace {

struct EvalOptions {
  std::string program, list, config, profile;
  std::vector<std::string> images;
};

void run_eval(const EvalOptions& o) {
  config::RobotSetup setup;
  config::ConfigError cerr;
  if (!config::load_setup(o.config, o.profile, setup, cerr))
    throw CommandError(cerr.message);
  std::vector<desktop::GrayImage> frames(o.images.size());
  for (std::size_t k = 0; k < o.images.size(); ++k) {
    std::string err;
    if (!desktop::load_gray_image(o.images[k], setup.robot.camera.width, setup.robot.camera.height, frames[k], err))
      throw CommandError(err);
  }
  auto interp = std::make_unique<Interpreter>(setup.profile);
  auto program = std::make_unique<Program>();
  auto set_frame = [&](std::size_t k) {
    const desktop::GrayImage& g = frames[k];
    if (!interp->set_image(g.pixels.data(), g.width, g.height, g.width))
      throw CommandError(o.images[k] + ": image " + std::to_string(g.width) + "x" + std::to_string(g.height) +
                         " exceeds the interpreter's " + std::to_string(kMaxWidth) + "x" + std::to_string(kMaxHeight));
  };

  if (!o.program.empty()) {
    LoadError err;
    if (!load_program_file(o.program, *program, err)) throw CommandError(err.to_string(o.program));
    set_frame(0);
    const EvalResult r = interp->run(*program);
    const DriveCommand c = drive_command(r.omega, r.v, setup.robot.drive_limits());
    std::fputs(format_eval_report(r, c, interp->image_cycles(), setup.profile).c_str(), stdout);
    if (!r.ok) throw CommandError("evaluation failed");
    return;
  }
  std::ifstream list(o.list);
  if (!list) throw CommandError(o.list + ": cannot open");
  std::string line;
  int index = 0, line_no = 0;
  while (std::getline(list, line)) {
    ++line_no;
    if (is_list_filler(line)) continue;
    LoadError err;
    if (!parse_expression(line, *program, err)) {
      err.line = line_no;
      throw CommandError(err.to_string(o.list));
    }
    for (std::size_t k = 0; k < frames.size(); ++k) {
      set_frame(k);
      std::fputs(format_eval_line(index, static_cast<int>(k), interp->run(*program)).c_str(), stdout);
    }
    ++index;
  }
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "Evaluate a program once on an image and print omega, V, the wheel speeds (equation 3) and the XScale cycles "
      "under the cost profile; prints exactly what `korevo-robot eval` prints on the robot");
  cmd->add_option("program", o->program, "program file (;; korevo-program 1)");
  cmd->add_option("--list", o->list, "program list instead: one expression a line; prints one line per program and "
                                     "image: program image omega_raw v_raw cycles");
  cmd->add_option("--image", o->images, "gray image: PGM, PNG, or a raw .yuv YUV420 frame of the camera's size "
                                       "(repeat for several)")
      ->required()
      ->allow_extra_args(false);  // --image A B: B is the program, as korevo-robot reads it
  o->config = config::kDefaultRobotPath;
  cmd->add_option("--config", o->config, "robot description, relative to the working directory")
      ->capture_default_str();
  cmd->add_option("--profile", o->profile, "cost profile (default: the one the robot description names)");
  cmd->callback([o] {
    if (o->program.empty() == o->list.empty())
      throw CommandError(o->program.empty() ? "eval: give a PROGRAM or --list FILE"
                                            : "eval: give a PROGRAM or --list FILE, not both");
    run_eval(*o);
  });
}

}  // namespace korevo::cli
