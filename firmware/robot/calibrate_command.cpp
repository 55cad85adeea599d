// korevo-robot calibrate and hil: the measurements behind the twin's models
// (docs/calibration.md).
#include <sys/stat.h>
#include <sys/utsname.h>
#include <time.h>

#include <cstdio>
#include <memory>
#include <string>

#include "calibration.hpp"
#include "command_args.hpp"
#include "commands.hpp"
#include "hil_server.hpp"
#include "korevo/config/file_write.hpp"
#include "korevo/hil/connection.hpp"
#include "robot_run.hpp"

namespace korevo::robot {
namespace {

std::vector<std::pair<std::string, std::string>> machine_meta(const config::RobotSetup& setup) {
  utsname u{};
  uname(&u);
  return {{"program", std::string("korevo-robot ") + KOREVO_VERSION},
          {"kernel", std::string(u.sysname) + " " + u.release},
          {"machine", u.machine},
          {"robot", setup.robot_path},
          {"profile", setup.profile_path}};
}

// Whole or absent, even if the robot's power goes.
// The output, before any work: not a folder, and its folder writable.
bool check_output(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    return std::fprintf(stderr, "korevo-robot calibrate: --out %s is a folder; name a file in it\n", path.c_str()),
           false;
  std::string err;
  if (!config::write_file_atomically(path + ".probe", "", err))
    return std::fprintf(stderr, "korevo-robot calibrate: --out %s: cannot write there (%s)\n", path.c_str(),
                        err.c_str()),
           false;
  std::remove((path + ".probe").c_str());
  return true;
}

// The samples, written whole; if that fails after all (a full disk), they
// go to standard output rather than being lost.
int write_samples(const std::string& path, const std::string& text) {
  std::string err;
  if (config::write_file_atomically(path, text, err)) return std::printf("wrote %s\n", path.c_str()), 0;
  std::fprintf(stderr, "korevo-robot calibrate: %s; the samples follow on standard output\n", err.c_str());
  std::fputs(text.c_str(), stdout);
  return 1;
}

std::uint32_t clock_resolution_ns() {
  timespec res{};
  clock_getres(CLOCK_MONOTONIC, &res);
  return static_cast<std::uint32_t>(res.tv_sec * 1'000'000'000 + res.tv_nsec);
}

}  // namespace

const char* const kCalibrateUsage =
    "usage: korevo-robot calibrate --out SAMPLES [--config FILE] [--profile FILE] [--quick] [--no-motors]\n"
    "       korevo-robot calibrate --motors --out SAMPLES [--config FILE]\n"
    "Timing (the default): times every primitive of the interpreter at the camera's image\n"
    "size, half and a quarter of it, the frame read-out, the controller loop and both motors'\n"
    "set-point writes, and writes the raw samples for `korevo fit-profile`. Takes one to two\n"
    "minutes; nothing moves (the set points written are 0).\n"
    "  --quick      short samples (5 ms, 2 of each): for testing the chain, not for a profile\n"
    "  --no-motors  skip the I2C timing (no motor controllers)\n"
    "Motors (--motors): MOVES THE ROBOT. Steps both wheels to 0.05, 0.10 and 0.20 m/s forwards\n"
    "and backwards, 1.5 s each with 1 s at rest between, logging the position registers every\n"
    "5 ms, for `korevo fit-motors`. Put the robot on a stand, or give it 50 cm each way.\n"
    "SIGINT or SIGTERM stop the motors.\n";

int calibrate_command(int argc, char** argv) {
  Args a;
  if (!parse("calibrate", argc, argv, a, "--out --config --profile --quick --no-motors --motors")) return 2;
  if (a.help) return std::fputs(kCalibrateUsage, stdout), 0;
  if (a.out.empty()) return std::fputs(kCalibrateUsage, stderr), 2;
  if (a.motors && (a.no_motors || a.quick))
    return std::fputs("korevo-robot calibrate: --motors does not go with --no-motors or --quick\n", stderr), 2;
  config::RobotSetup setup;
  if (!load("calibrate", a, setup)) return 2;
  // Can the samples be written? Asked before a run that would be lost; an
  // existing file is left as it is until the new one replaces it.
  if (!check_output(a.out)) return 2;
  install_stop_handlers();
  const hal::KoreMotorSettings ms = motor_settings(setup.robot);
  hal::KoreMotors motors(hal::linux_syscalls(), ms);
  std::string text;
  if (a.motors) {
    if (!motors.open()) return std::fprintf(stderr, "korevo-robot calibrate: %s\n", motors.error().c_str()), 3;
    arm_fatal_motor_stop(motors.bus_fd(), ms.left_address, ms.right_address);
    calibration::MotorSamples s;
    std::string err;
    const bool ok = calibrate_motors(hal::linux_syscalls(), motors, setup.robot, MotorCalibrationOptions{}, s, err);
    arm_fatal_motor_stop(-1, 0, 0);
    if (!ok) return std::fprintf(stderr, "korevo-robot calibrate --motors: %s (motors stopped)\n", err.c_str()), 4;
    s.meta = machine_meta(setup);
    text = calibration::format_motor_samples(s);
    std::fprintf(stderr, "korevo-robot calibrate: %zu motor samples\n", s.samples.size());
  } else {
    const bool have_motors = !a.no_motors && motors.open();
    if (!a.no_motors && !have_motors)
      std::fprintf(stderr, "korevo-robot calibrate: no motor timing (%s); the fit keeps the profile's value\n",
                   motors.error().c_str());
    TimingOptions o;
    o.width = setup.robot.camera.width;
    o.height = setup.robot.camera.height;
    if (a.quick) o.sample_ns = 5'000'000, o.samples_per_case = 2;
    calibration::TimingSamples s;
    if (!measure_timing(setup.profile, o, have_motors ? &motors : nullptr, s, stderr)) return 1;
    s.meta = machine_meta(setup);
    if (a.quick) s.meta.emplace_back("quick", "yes");
    text = calibration::format_timing_samples(s);
    std::fprintf(stderr, "korevo-robot calibrate: %zu timing samples; clock resolution %lld ns\n", s.samples.size(),
                 static_cast<long long>(s.clock_resolution_ns));
  }
  return write_samples(a.out, text);
}

const char* const kHilUsage =
    "usage: korevo-robot hil --listen ADDRESS:PORT [--key FILE] [--config FILE] [--profile FILE]\n"
    "                        [--sessions N] [--idle-timeout S] [--session-limit S] [--frame-budget-ms MS]\n"
    "Serves hardware-in-the-loop sessions for `korevo hil --robot ADDRESS:PORT`: evaluates the\n"
    "desktop's program on every frame it sends and answers with the outputs and the measured\n"
    "times. The motors are never used. One session at a time; a second client is told at once\n"
    "that the robot is busy. Ends on SIGINT/SIGTERM (within one image operation), or after N\n"
    "sessions.\n"
    "  --listen ADDRESS:PORT  one unicast IPv4 address of this robot (not 0.0.0.0, a broadcast or\n"
    "                         multicast address); port 0: any free port, printed\n"
    "  --key FILE             a shared key (64 hex digits, mode 0600): every message is then\n"
    "                         authenticated, and clients without the key are refused\n"
    "  --idle-timeout S       longest wait for the next frame (default 30)\n"
    "  --session-limit S      longest session (default 3600)\n"
    "  --frame-budget-ms MS   a frame's evaluations (all repeats) running longer are abandoned and\n"
    "                         answered as over budget (default 60000)\n"
    "Without --key anyone who can reach the port can make the robot compute (never move):\n"
    "docs/calibration.md, \"Trust\".\n";

int hil_command(int argc, char** argv) {
  Args a;
  if (!parse("hil", argc, argv, a,
             "--listen --key --config --profile --sessions --idle-timeout --session-limit --frame-budget-ms"))
    return 2;
  if (a.help) return std::fputs(kHilUsage, stdout), 0;
  if (a.listen.empty()) return std::fputs(kHilUsage, stderr), 2;
  hil::Endpoint at;
  std::string err;
  if (!hil::parse_endpoint(a.listen, at, err)) return std::fprintf(stderr, "korevo-robot hil: --listen: %s\n", err.c_str()), 2;
  if (!hil::is_listenable(at.address, err)) return std::fprintf(stderr, "korevo-robot hil: --listen: %s\n", err.c_str()), 2;
  hil::SharedKey key;
  if (!a.key.empty() && !hil::load_shared_key(a.key, key, err))
    return std::fprintf(stderr, "korevo-robot hil: --key %s\n", err.c_str()), 2;
  config::RobotSetup setup;
  if (!load("hil", a, setup)) return 2;
  install_stop_handlers();
  hil::Listener listener;
  if (!listener.open(at, err)) return std::fprintf(stderr, "korevo-robot hil: %s\n", err.c_str()), 3;
  at.port = listener.port();
  std::printf("korevo-robot hil: listening on %s (motors not used; %s)\n", hil::to_string(at).c_str(),
              a.key.empty() ? "no key: anyone who reaches this port may use it" : "messages authenticated with the key");
  std::fflush(stdout);
  auto interp = std::make_unique<Interpreter>(setup.profile);
  HilServerOptions o;
  o.idle_timeout_ms = a.idle_timeout_s * 1000;
  o.session_limit_ms = a.session_limit_s * 1000;
  o.frame_budget_ms = a.frame_budget_ms;
  o.key = a.key.empty() ? nullptr : &key;
  o.clock_resolution_ns = clock_resolution_ns();
  utsname u{};
  uname(&u);
  o.robot_text = std::string("korevo-robot ") + KOREVO_VERSION + " on " + u.sysname + " " + u.release + " " + u.machine;
  run_hil_server(listener, *interp, o, a.sessions, stderr);
  return 0;
}

}  // namespace korevo::robot
