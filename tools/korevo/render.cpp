// korevo render: the robot's camera view at a pose in a seeded world, like
// figures 3 and 4 of the paper.
#include <cmath>
#include <cstdio>
#include <memory>

#include "command_support.hpp"
#include "commands.hpp"
#include "korevo/config/config.hpp"
#include "korevo/core/yuv420.hpp"
#include "korevo/desktop/image_file.hpp"
#include "korevo/desktop/run.hpp"

namespace korevo::cli {

void add_render_command(CLI::App& app) {
  struct Options {
    std::string pose, config = config::kDefaultRobotPath, out;
    std::uint64_t seed = 1;
    WorldOptions world;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("render",
                                     "Render the robot camera's view at a pose in a seeded world; writes "
                                     "the Y plane the program sees (PNG, PGM) or the whole YUV420 frame (.yuv)");
  cmd->add_option("--pose", o->pose,
                  "X,Y,HEADING: metres from the floor's centre, heading in degrees "
                  "counter-clockwise from east")
      ->required();
  cmd->add_option("--seed", o->seed,
                  "world seed (the world of korevo arena --seed and of korevo simulate --seed's "
                  "first run)")
      ->capture_default_str();
  o->world.declare(cmd, "gray", true);
  cmd->add_option("--config", o->config, "robot description (camera geometry)")->capture_default_str();
  cmd->add_option("--out", o->out, "output: .png or .pgm (Y plane), or .yuv (YUV420 frame)")->required();
  cmd->callback([o] {
    desktop::Pose pose;
    double heading_deg = 0;
    char c1 = 0, c2 = 0;
    if (std::sscanf(o->pose.c_str(), "%lf%c%lf%c%lf", &pose.x, &c1, &pose.y, &c2, &heading_deg) != 5 || c1 != ',' ||
        c2 != ',' || !std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(heading_deg))
      throw CommandError("render: --pose must be X,Y,HEADING, got '" + o->pose + "'");
    pose.heading = heading_deg * M_PI / 180;
    config::RobotDescription robot;
    Error cerr;
    if (!config::load_robot(o->config, robot, cerr)) throw CommandError(cerr.to_string());
    const desktop::Twin twin = o->world.twin(robot);
    // The world of `korevo arena --seed S` and of `korevo simulate --seed S`'s first run.
    const desktop::World world = twin.scenario(o->seed, 0).world;
    const config::CameraDescription& cd = robot.camera;
    std::unique_ptr<desktop::ViewCamera> camera;
    try {
      camera = twin.camera(world);
    } catch (const std::exception& e) {
      throw CommandError(std::string("render: ") + e.what());
    }
    std::vector<std::uint8_t> frame(yuv420_bytes(cd.width, cd.height, cd.width));
    camera->render_yuv420(pose, twin.view(), frame.data());
    if (o->out.size() > 4 && o->out.compare(o->out.size() - 4, 4, ".yuv") == 0) {
      write_file_or_throw(o->out, std::string(frame.begin(), frame.end()));
    } else {
      const GrayImage y{cd.width, cd.height,
                        std::vector<std::uint8_t>(frame.begin(), frame.begin() + cd.width * cd.height)};
      Error err;
      if (!desktop::save_gray_png(o->out, y, err)) throw CommandError(err.to_string());
    }
  });
}

}  // namespace korevo::cli
