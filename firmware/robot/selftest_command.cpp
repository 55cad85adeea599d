// korevo-robot selftest: probe the camera and the motors the description names.
#include <sys/utsname.h>
#include <time.h>

#include <cstdio>

#include "command_args.hpp"
#include "commands.hpp"
#include "korevo/config/config.hpp"
#include "korevo/hal/koremotor.hpp"
#include "korevo/hal/v4l2_camera.hpp"
#include "robot_run.hpp"

namespace korevo::robot {

const char* const kSelftestUsage =
    "usage: korevo-robot selftest [--config FILE] [--libv4l2]\n"
    "Probes the camera and the motors the robot description names and reports what it\n"
    "found, with the kernel version, this binary's ABI and the monotonic clock's resolution.\n";

int selftest_command(int argc, char** argv) {
  Args a;
  int exit_code = 0;
  if (!parse_command("selftest", argc, argv, a, "--config --libv4l2", kSelftestUsage, nullptr, exit_code))
    return exit_code;
  config::RobotSetup setup;
  if (!load("selftest", a, setup)) return 2;
  utsname u{};
  uname(&u);
  std::printf("kernel      %s %s %s\n", u.sysname, u.release, u.machine);
#if defined(__arm__)
  std::printf("binary      ARM %s, %s float, static\n",
#if defined(__ARM_EABI__)
              "EABI",
#else
              "OABI",
#endif
#if defined(__ARM_PCS_VFP)
              "hard"
#else
              "soft"
#endif
  );
#else
  std::printf("binary      %s (a host build)\n", u.machine);
#endif
  timespec res{};
  clock_getres(CLOCK_MONOTONIC, &res);
  std::printf("clock       CLOCK_MONOTONIC resolution %ld ns%s\n", res.tv_nsec,
              res.tv_nsec >= 1'000'000 ? " (no high-resolution timers: time steps with this tick)" : "");
  int failures = 0;
  hal::Syscalls* cam = camera_calls("selftest", a);
  if (!cam) return 2;
  hal::V4l2Camera camera(*cam, camera_settings(setup.robot));
  if (camera.open()) {
    std::printf("camera      %s: %s, %dx%d YUV420, %d bytes a row, %u bytes a frame, %.1f FPS\n",
                setup.robot.camera.device.c_str(), camera.driver().c_str(), camera.width(), camera.height(),
                camera.bytes_per_line(), camera.image_size(), 1 / camera.frame_interval_s());
    for (const hal::CameraControl& c : camera.controls())
      std::printf("  control   %-32s %d (%d..%d)\n", c.name.c_str(), c.value, c.minimum, c.maximum);
  } else {
    std::printf("camera      FAILED: %s\n", camera.error().to_string().c_str());
    ++failures;
  }
  const hal::KoreMotorSettings ms = motor_settings(setup.robot);
  hal::KoreMotors motors(hal::linux_syscalls(), ms);
  if (motors.open()) {
    motors.check_errors();
    std::printf("motors      %s: left 0x%02X firmware %d.%d, right 0x%02X firmware %d.%d, error flags 0x%02X 0x%02X\n",
                ms.device.c_str(), ms.left_address, motors.version(0) >> 4, motors.version(0) & 15, ms.right_address,
                motors.version(1) >> 4, motors.version(1) & 15, motors.stats().last_error_flags[0],
                motors.stats().last_error_flags[1]);
    motors.stop();
  } else {
    std::printf("motors      FAILED: %s\n", motors.error().to_string().c_str());
    ++failures;
  }
  return failures ? 1 : 0;
}

}  // namespace korevo::robot
