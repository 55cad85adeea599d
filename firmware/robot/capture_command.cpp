// korevo-robot capture: camera frames saved for comparison with `korevo render`.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "command_args.hpp"
#include "commands.hpp"
#include "korevo/config/config.hpp"
#include "korevo/files/file_write.hpp"
#include "korevo/hal/v4l2_camera.hpp"
#include "robot_run.hpp"

namespace korevo::robot {

const char* const kCaptureUsage =
    "usage: korevo-robot capture --frames N --out DIR [--config FILE] [--libv4l2]\n"
    "Saves N camera frames as DIR/frame-NNN.pgm (the Y plane the program sees) and\n"
    "DIR/frame-NNN.yuv (the whole YUV420 frame), to compare with `korevo render`.\n";

int capture_command(int argc, char** argv) {
  Args a;
  int exit_code = 0;
  if (!parse_command("capture", argc, argv, a, "--frames --out --config --libv4l2", kCaptureUsage, "--out", exit_code))
    return exit_code;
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
    auto rows = [](std::string& out, const std::uint8_t* plane, int width, int height, int stride) {
      for (int r = 0; r < height; ++r)
        out.append(reinterpret_cast<const char*>(plane) + static_cast<std::ptrdiff_t>(r) * stride,
                   static_cast<std::size_t>(width));
    };
    std::string pgm = "P5\n" + std::to_string(f.width) + " " + std::to_string(f.height) + "\n255\n";
    rows(pgm, f.data, f.width, f.height, f.bytes_per_line);
    // The .yuv frame without the row padding, as the readers expect it.
    std::string yuv;
    const int cw = f.width / 2, ch = f.height / 2, cstride = f.bytes_per_line / 2;
    const std::uint8_t* u = f.data + static_cast<std::ptrdiff_t>(f.bytes_per_line) * f.height;
    rows(yuv, f.data, f.width, f.height, f.bytes_per_line);
    rows(yuv, u, cw, ch, cstride);
    rows(yuv, u + static_cast<std::ptrdiff_t>(cstride) * ch, cw, ch, cstride);
    Error err;
    if (!files::write_file(a.out + name + ".pgm", pgm, err) || !files::write_file(a.out + name + ".yuv", yuv, err)) {
      std::fprintf(stderr, "korevo-robot capture: %s\n", err.to_string().c_str());
      return 1;
    }
  }
  std::printf("captured %d frames into %s (%u dropped)\n", a.frames, a.out.c_str(), camera.stats().dropped);
  return 0;
}

}  // namespace korevo::robot
