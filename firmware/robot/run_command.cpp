// korevo-robot run, selftest and capture: the commands that use the robot's
// camera and motors.
#include <sys/utsname.h>
#include <time.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "command_args.hpp"
#include "commands.hpp"
#include "korevo/config/config.hpp"
#include "korevo/config/provenance.hpp"
#include "korevo/core/program_text.hpp"
#include "korevo/hal/koremotor.hpp"
#include "korevo/hal/v4l2_camera.hpp"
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
  if (!parse("run", argc, argv, a, "PROGRAM --config --profile --seconds --telemetry --libv4l2")) return 2;
  if (a.help) {
    std::fputs(kRunUsage, stdout);
    return 0;
  }
  if (a.positional.empty()) {
    std::fputs(kRunUsage, stderr);
    return 2;
  }
  config::RobotSetup setup;
  if (!load("run", a, setup)) return 2;
  auto program = std::make_unique<Program>();
  Error le;
  if (!load_program_file(a.positional, *program, le)) {
    std::fprintf(stderr, "korevo-robot run: %s\n", le.to_string().c_str());
    return 2;
  }
  std::ifstream f(a.positional, std::ios::binary);
  std::string head(4096, '\0');
  f.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(f.gcount()));
  for (const std::string& w :
       config::provenance_warnings(config::read_provenance(head), setup.robot_path, setup.profile_path))
    std::fprintf(stderr, "korevo-robot run: %s\n", w.c_str());
  RunOptions opt;
  opt.seconds = a.seconds;
  opt.telemetry_path = a.telemetry;
  hal::Syscalls* cam = camera_calls("run", a);
  if (!cam) return 2;
  const RunReport r = run_robot(hal::linux_syscalls(), setup, *program, opt, stderr, cam);
  return r.exit_code;
}

const char* const kSelftestUsage =
    "usage: korevo-robot selftest [--config FILE] [--libv4l2]\n"
    "Probes the camera and the motors the robot description names and reports what it\n"
    "found, with the kernel version, this binary's ABI and the monotonic clock's resolution.\n";

int selftest_command(int argc, char** argv) {
  Args a;
  if (!parse("selftest", argc, argv, a, "--config --libv4l2")) return 2;
  if (a.help) {
    std::fputs(kSelftestUsage, stdout);
    return 0;
  }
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

const char* const kCaptureUsage =
    "usage: korevo-robot capture --frames N --out DIR [--config FILE] [--libv4l2]\n"
    "Saves N camera frames as DIR/frame-NNN.pgm (the Y plane the program sees) and\n"
    "DIR/frame-NNN.yuv (the whole YUV420 frame), to compare with `korevo render`.\n";

int capture_command(int argc, char** argv) {
  Args a;
  if (!parse("capture", argc, argv, a, "--frames --out --config --libv4l2")) return 2;
  if (a.help) {
    std::fputs(kCaptureUsage, stdout);
    return 0;
  }
  if (a.out.empty()) {
    std::fputs(kCaptureUsage, stderr);
    return 2;
  }
  config::RobotSetup setup;
  if (!load("capture", a, setup)) return 2;
  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  hal::Syscalls* cam = camera_calls("capture", a);
  if (!cam) return 2;
  hal::Syscalls& sys = *cam;
  hal::V4l2Camera camera(sys, camera_settings(setup.robot));
  if (!camera.open()) {
    std::fprintf(stderr, "korevo-robot capture: %s\n", camera.error().to_string().c_str());
    return 1;
  }
  for (int k = 0; k < a.frames; ++k) {
    hal::Frame f;
    if (camera.next_frame(sys.monotonic_us() + 2'000'000, f) != hal::CameraStatus::Ok) {
      std::fprintf(stderr, "korevo-robot capture: no frame: %s\n", camera.error().to_string().c_str());
      return 1;
    }
    char name[64];
    std::snprintf(name, sizeof name, "/frame-%03d", k);
    std::ofstream pgm(a.out + name + ".pgm", std::ios::binary);
    pgm << "P5\n" << f.width << " " << f.height << "\n255\n";
    for (int r = 0; r < f.height; ++r)
      pgm.write(reinterpret_cast<const char*>(f.data) + static_cast<std::ptrdiff_t>(r) * f.bytes_per_line, f.width);
    // The .yuv frame without the row padding, as the readers expect it.
    std::ofstream yuv(a.out + name + ".yuv", std::ios::binary);
    const int cw = f.width / 2, ch = f.height / 2, cstride = f.bytes_per_line / 2;
    const std::uint8_t* u = f.data + static_cast<std::ptrdiff_t>(f.bytes_per_line) * f.height;
    const std::uint8_t* v = u + static_cast<std::ptrdiff_t>(cstride) * ch;
    for (int r = 0; r < f.height; ++r)
      yuv.write(reinterpret_cast<const char*>(f.data) + static_cast<std::ptrdiff_t>(r) * f.bytes_per_line, f.width);
    for (const std::uint8_t* plane : {u, v})
      for (int r = 0; r < ch; ++r)
        yuv.write(reinterpret_cast<const char*>(plane) + static_cast<std::ptrdiff_t>(r) * cstride, cw);
    if (!pgm || !yuv) {
      std::fprintf(stderr, "korevo-robot capture: %s: cannot write\n", a.out.c_str());
      return 1;
    }
  }
  std::printf("captured %d frames into %s (%u dropped)\n", a.frames, a.out.c_str(), camera.stats().dropped);
  return 0;
}

}  // namespace korevo::robot
