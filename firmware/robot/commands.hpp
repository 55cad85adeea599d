#pragma once
// korevo-robot's commands: each takes the arguments after its name and has
// its usage text, which its --help prints and the program's --help lists.

namespace korevo::robot {

struct Command {
  const char* name;
  int (*run)(int argc, char** argv);
  const char* const* usage;  // "usage: korevo-robot NAME ..." lines, then what it does
  const char* summary;       // one line for korevo-robot --help
};

// eval_command.cpp
int eval_command(int argc, char** argv);
extern const char* const kEvalUsage;
// run_command.cpp
int run_command(int argc, char** argv);
extern const char* const kRunUsage;
// selftest_command.cpp
int selftest_command(int argc, char** argv);
extern const char* const kSelftestUsage;
// capture_command.cpp
int capture_command(int argc, char** argv);
extern const char* const kCaptureUsage;
// calibrate_command.cpp
int calibrate_command(int argc, char** argv);
extern const char* const kCalibrateUsage;
// hil_command.cpp
int hil_command(int argc, char** argv);
extern const char* const kHilUsage;

}  // namespace korevo::robot
