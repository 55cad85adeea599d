// korevo-robot: the program that runs on the KoreBot.
#include <cstdio>
#include <cstring>
#include <string>

#include "commands.hpp"
#include "korevo/core/interpreter.hpp"

namespace {

constexpr const char* kUsage =
    "korevo-robot: drive a KoreBot with an evolved korevo program\n"
    "\n"
    "usage:\n"
    "  korevo-robot eval PROGRAM --image FILE [--config FILE] [--profile FILE]\n"
    "      Evaluate PROGRAM once on a gray image (binary PGM, or a raw .yuv\n"
    "      YUV420 frame of the camera's size) and print omega, V, the wheel\n"
    "      speeds and the cycles under the cost profile. Prints exactly what\n"
    "      `korevo eval` prints on the desktop.\n"
    "  korevo-robot eval --list PROGRAMS --image FILE [--image FILE ...] [--config FILE]\n"
    "      Evaluate every program of a program list (one expression a line) on\n"
    "      every image; one line each: program image omega_raw v_raw cycles.\n"
    "  korevo-robot run PROGRAM [--seconds S] [--telemetry FILE] [--config FILE]\n"
    "      Drive the robot with PROGRAM through the controller loop the simulation\n"
    "      runs; SIGINT/SIGTERM and a 200 ms watchdog stop the motors.\n"
    "  korevo-robot selftest [--config FILE]\n"
    "      Probe the camera and the motors; report the kernel, ABI and clock.\n"
    "  korevo-robot capture --frames N --out DIR [--config FILE]\n"
    "      Save N camera frames (PGM and .yuv) to compare with `korevo render`.\n"
    "  korevo-robot calibrate --out SAMPLES [--quick] [--no-motors]\n"
    "      Time every primitive, the frame read-out, the loop and the motors' I2C writes\n"
    "      for `korevo fit-profile` (docs/calibration.md). Nothing moves.\n"
    "  korevo-robot calibrate --motors --out SAMPLES\n"
    "      Speed steps on both wheels (MOVES THE ROBOT) for `korevo fit-motors`.\n"
    "  korevo-robot hil --listen ADDRESS:PORT [--sessions N]\n"
    "      Serve hardware-in-the-loop runs of `korevo hil`: evaluate the frames the\n"
    "      desktop sends and answer with the outputs and measured times. No motors.\n"
    "  korevo-robot --help | --version\n"
    "\n"
    "options:\n"
    "  --config FILE   robot description (default: configs/korebot.toml)\n"
    "  --profile FILE  cost profile (default: the one the description names)\n";

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  if (std::strcmp(argv[1], "--version") == 0) {
    std::printf("korevo-robot %s\ninterpreter storage: %zu bytes (images up to %dx%d)\n", KOREVO_VERSION,
                korevo::Interpreter::storage_bytes(), korevo::kMaxWidth, korevo::kMaxHeight);
    return 0;
  }
  const std::string command = argv[1];
  if (command == "eval") return korevo::robot::eval_command(argc - 2, argv + 2);
  if (command == "run") return korevo::robot::run_command(argc - 2, argv + 2);
  if (command == "selftest") return korevo::robot::selftest_command(argc - 2, argv + 2);
  if (command == "capture") return korevo::robot::capture_command(argc - 2, argv + 2);
  if (command == "calibrate") return korevo::robot::calibrate_command(argc - 2, argv + 2);
  if (command == "hil") return korevo::robot::hil_command(argc - 2, argv + 2);
  std::fprintf(stderr, "korevo-robot: unknown command '%s' (try --help)\n", command.c_str());
  return 2;
}
