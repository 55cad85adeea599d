// korevo eval: one evaluation of a program on an image, as the robot does it.
#include <cstdio>
#include <memory>
#include <vector>

#include "commands.hpp"
#include "korevo/config/config.hpp"
#include "korevo/eval/eval_session.hpp"
#include "korevo/desktop/image_file.hpp"

namespace korevo::cli {
namespace {

struct EvalOptions {
  std::string program, list, config, profile;
  std::vector<std::string> images;
};

void run_eval(const EvalOptions& o) {
  config::RobotSetup setup;
  Error cerr;
  if (!config::load_setup(o.config, o.profile, setup, cerr)) throw CommandError(cerr.to_string());
  eval::EvalRequest request{o.program, o.list, std::vector<GrayImage>(o.images.size()), o.images};
  for (std::size_t k = 0; k < o.images.size(); ++k) {
    Error err;
    if (!desktop::load_gray_image(o.images[k], setup.robot.camera.width, setup.robot.camera.height, request.frames[k],
                                  err))
      throw CommandError(err.to_string());
  }
  Error err;
  if (!eval::run_eval(setup, request, stdout, err)) throw CommandError(err.to_string());
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "Evaluate a program once on an image and print omega, V, the wheel speeds (equation 3) and the XScale cycles "
      "under the cost profile; prints exactly what `korevo-robot eval` prints on the robot");
  cmd->add_option("program", o->program, "program file (;; korevo-program 1)");
  cmd->add_option("--list", o->list,
                  "program list instead: one expression a line; prints one line per program and "
                  "image: program image omega_raw v_raw cycles");
  cmd->add_option("--image", o->images,
                  "gray image: PGM, PNG, or a raw .yuv YUV420 frame of the camera's size "
                  "(repeat for several)")
      ->required()
      ->allow_extra_args(false);  // --image A B: B is the program, as korevo-robot reads it
  o->config = config::kDefaultRobotPath;
  cmd->add_option("--config", o->config, "robot description, relative to the working directory")->capture_default_str();
  cmd->add_option("--profile", o->profile, "cost profile (default: the one the robot description names)");
  cmd->callback([o] {
    if (o->program.empty() == o->list.empty())
      throw CommandError(o->program.empty() ? "eval: give a PROGRAM or --list FILE"
                                            : "eval: give a PROGRAM or --list FILE, not both");
    run_eval(*o);
  });
}

}  // namespace korevo::cli
