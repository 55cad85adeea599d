// korevo-robot run: drive the robot with a program.
#include <cstdio>
#include <memory>
#include <string>

#include "command_args.hpp"
#include "commands.hpp"
#include "korevo/config/config.hpp"
#include "korevo/config/provenance.hpp"
#include "korevo/core/program_text.hpp"
#include "korevo/files/core_files.hpp"
#include "robot_run.hpp"

namespace korevo::robot {

const char* const kRunUsage =
    "usage: korevo-robot run PROGRAM [--config FILE] [--profile FILE] [--seconds S] [--telemetry FILE]\n"
    "Loads and checks PROGRAM (a bad file is refused before the motors move), opens the\n"
    "camera and the motors and drives the robot with the controller loop the simulation\n"
    "runs. SIGINT or SIGTERM stop the motors and end the run; a watchdog stops them when\n"
    "the loop misses its 200 ms deadline.\n"
    "  --seconds S       run-time limit (default: until stopped)\n"
    "  --telemetry FILE  per-frame telemetry ring (default: korevo-telemetry.bin; docs/robot.md)\n"
    "  --libv4l2         the camera through libv4l2 (cameras without YUV420; host builds with libv4l2)\n";

int run_command(int argc, char** argv) {
  Args a;
  int exit_code = 0;
  if (!parse_command("run", argc, argv, a, "PROGRAM --config --profile --seconds --telemetry --libv4l2", kRunUsage,
                     "PROGRAM", exit_code))
    return exit_code;
  config::RobotSetup setup;
  if (!load("run", a, setup)) return 2;
  auto program = std::make_unique<Program>();
  Error le;
  std::string text;
  if (!files::load_program_file(a.positional, *program, le, &text)) {
    std::fprintf(stderr, "korevo-robot run: %s\n", le.to_string().c_str());
    return 2;
  }
  for (const std::string& w :
       config::provenance_warnings(config::read_provenance(text), setup.robot_path, setup.profile_path))
    std::fprintf(stderr, "korevo-robot run: %s\n", w.c_str());
  RunOptions opt;
  opt.seconds = a.seconds;
  opt.telemetry_path = a.telemetry;
  hal::Syscalls* cam = camera_calls("run", a);
  if (!cam) return 2;
  const RunReport r = run_robot(hal::linux_syscalls(), setup, *program, opt, stderr, cam);
  return r.exit_code;
}

}  // namespace korevo::robot
