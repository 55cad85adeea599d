#pragma once

namespace korevo::robot {

// `korevo-robot eval ...`; argv holds the arguments after "eval".
int eval_command(int argc, char** argv);
// `korevo-robot run|selftest|capture ...` (run_command.cpp).
int run_command(int argc, char** argv);
int selftest_command(int argc, char** argv);
int capture_command(int argc, char** argv);
// `korevo-robot calibrate|hil ...` (calibrate_command.cpp).
int calibrate_command(int argc, char** argv);
int hil_command(int argc, char** argv);

}  // namespace korevo::robot
