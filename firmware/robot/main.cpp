// korevo-robot: the program that runs on the KoreBot.
#include <cstdio>
#include <cstring>
#include <string>

#include "commands.hpp"
#include "korevo/core/interpreter.hpp"

namespace {

using korevo::robot::Command;
const Command kCommands[] = {
    {"eval", korevo::robot::eval_command, &korevo::robot::kEvalUsage,
     "evaluate a program (or a program list) on images, printing what `korevo eval` prints"},
    {"run", korevo::robot::run_command, &korevo::robot::kRunUsage,
     "drive the robot with a program through the controller loop the simulation runs"},
    {"selftest", korevo::robot::selftest_command, &korevo::robot::kSelftestUsage,
     "probe the camera and the motors; report the kernel, ABI and clock"},
    {"capture", korevo::robot::capture_command, &korevo::robot::kCaptureUsage,
     "save camera frames (PGM and .yuv) to compare with `korevo render`"},
    {"calibrate", korevo::robot::calibrate_command, &korevo::robot::kCalibrateUsage,
     "time the primitives, read-out, loop and motors; or, with --motors, speed steps (MOVES THE ROBOT)"},
    {"hil", korevo::robot::hil_command, &korevo::robot::kHilUsage,
     "serve hardware-in-the-loop runs of `korevo hil` (no motors)"},
};

// Each command's own usage lines (its text up to the first line that does
// not begin a usage), so that they are written once, in the command.
void print_usage(std::FILE* out) {
  std::fputs("korevo-robot: drive a KoreBot with an evolved korevo program\n\nusage:\n", out);
  for (const Command& c : kCommands) {
    std::fprintf(out, "  %s:\n", c.summary);
    const char* p = *c.usage;
    while (*p) {
      const char* end = std::strchr(p, '\n');
      const std::size_t n = end ? static_cast<std::size_t>(end - p) : std::strlen(p);
      // "usage: ..." and its continuations, indented by the 7 columns of "usage: ".
      const bool usage_line = n > 7 && (std::strncmp(p, "usage: ", 7) == 0 || std::strncmp(p, "       ", 7) == 0);
      if (!usage_line) break;
      std::fprintf(out, "    %.*s\n", static_cast<int>(n - 7), p + 7);
      p = end ? end + 1 : p + n;
    }
  }
  std::fputs(
      "  korevo-robot --help | --version\n\n"
      "korevo-robot COMMAND --help says what each option does.\n",
      out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    print_usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  if (std::strcmp(argv[1], "--version") == 0) {
    std::printf("korevo-robot %s\ninterpreter storage: %zu bytes (images up to %dx%d)\n", KOREVO_VERSION,
                korevo::Interpreter::storage_bytes(), korevo::kMaxWidth, korevo::kMaxHeight);
    return 0;
  }
  const std::string command = argv[1];
  for (const Command& c : kCommands)
    if (command == c.name) return c.run(argc - 2, argv + 2);
  std::fprintf(stderr, "korevo-robot: unknown command '%s' (try --help)\n", command.c_str());
  return 2;
}
