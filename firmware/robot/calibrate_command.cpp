// korevo-robot calibrate: the measurements behind the twin's models
// (docs/calibration.md).
#include <sys/stat.h>
#include <sys/utsname.h>

#include <cstdio>
#include <memory>
#include <string>

#include "calibration.hpp"
#include "command_args.hpp"
#include "commands.hpp"
#include "korevo/files/file_write.hpp"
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
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    std::fprintf(stderr, "korevo-robot calibrate: --out %s is a folder; name a file in it\n", path.c_str());
    return false;
  }
  Error err;
  if (!files::write_file(path + ".probe", "", err)) {
    std::fprintf(stderr, "korevo-robot calibrate: --out %s: cannot write there (%s)\n", path.c_str(),
                 err.to_string().c_str());
    return false;
  }
  std::remove((path + ".probe").c_str());
  return true;
}

// The samples, written whole; if that fails after all (a full disk), they
// go to standard output rather than being lost.
int write_samples(const std::string& path, const std::string& text) {
  Error err;
  if (files::write_file(path, text, err)) {
    std::printf("wrote %s\n", path.c_str());
    return 0;
  }
  std::fprintf(stderr, "korevo-robot calibrate: %s; the samples follow on standard output\n", err.to_string().c_str());
  std::fputs(text.c_str(), stdout);
  return 1;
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
  int exit_code = 0;
  if (!parse_command("calibrate", argc, argv, a, "--out --config --profile --quick --no-motors --motors",
                     kCalibrateUsage, "--out", exit_code))
    return exit_code;
  if (a.motors && (a.no_motors || a.quick)) {
    std::fputs("korevo-robot calibrate: --motors does not go with --no-motors or --quick\n", stderr);
    return 2;
  }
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
    if (!motors.open()) {
      std::fprintf(stderr, "korevo-robot calibrate: %s\n", motors.error().to_string().c_str());
      return 3;
    }
    arm_fatal_motor_stop(motors.bus_fd(), ms.left_address, ms.right_address);
    calibration::MotorSamples s;
    Error err;
    const bool ok = calibrate_motors(hal::linux_syscalls(), motors, setup.robot, MotorCalibrationOptions{}, s, err);
    arm_fatal_motor_stop(-1, 0, 0);
    if (!ok) {
      std::fprintf(stderr, "korevo-robot calibrate --motors: %s (motors stopped)\n", err.to_string().c_str());
      return 4;
    }
    s.meta = machine_meta(setup);
    text = calibration::format_motor_samples(s);
    std::fprintf(stderr, "korevo-robot calibrate: %zu motor samples\n", s.samples.size());
  } else {
    const bool have_motors = !a.no_motors && motors.open();
    if (!a.no_motors && !have_motors)
      std::fprintf(stderr, "korevo-robot calibrate: no motor timing (%s); the fit keeps the profile's value\n",
                   motors.error().to_string().c_str());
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

}  // namespace korevo::robot
