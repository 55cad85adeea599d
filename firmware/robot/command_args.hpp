#pragma once
// The options korevo-robot's device commands share, and their reading.
#include <string>
#include <string_view>

#include "korevo/config/config.hpp"
#include "korevo/hal/syscalls.hpp"

namespace korevo::robot {

struct Args {
  std::string positional, config = config::kDefaultRobotPath, profile, out, telemetry = "korevo-telemetry.bin";
  std::string listen;  // hil: ADDRESS:PORT
  double seconds = 0;
  int frames = 10;
  int sessions = 0;  // hil: end after this many sessions (0: until stopped)
  std::string key;   // hil: shared key file
  int idle_timeout_s = 30, session_limit_s = 3600, frame_budget_ms = 60'000;  // hil
  bool help = false, libv4l2 = false, motors = false, quick = false, no_motors = false;
};

// False (message printed) on a bad argument. `accepted` lists the command's
// options, space-separated, and PROGRAM when it takes a positional argument:
// an option of another command is refused by name.
bool parse(const char* cmd, int argc, char** argv, Args& a, std::string_view accepted);
// A command's way in: parse(), then --help prints `usage` (exit code 0), and
// a bad argument or a missing `required` one (PROGRAM, --out or --listen;
// nullptr for none) prints why and the usage (exit code 2). False with
// `exit_code` set when the command ends here.
bool parse_command(const char* cmd, int argc, char** argv, Args& a, std::string_view accepted, const char* usage,
                   const char* required, int& exit_code);
// The camera's system calls: raw, or through libv4l2 with --libv4l2.
hal::Syscalls* camera_calls(const char* cmd, const Args& a);
// The robot description and cost profile the options name.
bool load(const char* cmd, const Args& a, config::RobotSetup& setup);

}  // namespace korevo::robot
