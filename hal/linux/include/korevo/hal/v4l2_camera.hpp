#pragma once
// The robot's camera through Video4Linux2 with raw ioctls: YUV420 (YU12) at
// the configured size, then the frame rate; 2 to 4 mmap buffers; opened
// non-blocking and waited for in poll; always the newest frame (drain,
// re-queue all but the last, count drops by sequence); the driver's stride
// and image size honoured; capture timestamps. Faults: a buffer flagged as
// an error is skipped, EINTR retried, EIO, ENODEV and POLLERR close the
// device and reopen it with back-off, a camera that stops delivering is seen
// at the deadline. The controller stops the motors on any fault.
#include <cstdint>
#include <string>
#include <vector>

#include "korevo/core/error.hpp"
#include "korevo/hal/camera.hpp"
#include "korevo/hal/syscalls.hpp"

namespace korevo::hal {

// What the driver is told; the camera's values come from the robot
// description (config::CameraDescription, which holds their defaults and
// meanings, by korevo::robot::camera_settings), so only the driver's own
// buffering and back-off have defaults here.
struct V4l2Settings {
  std::string device;
  int width = 0, height = 0;
  int fps = 0;
  int buffers = 3;                                   // 2 to 4
  int exposure = -1, gain = -1, white_balance = -1;  // fixed controls; -1 leaves the driver's value
  std::int64_t reopen_backoff_us = 100'000;          // first back-off; doubles up to 2 s
};

struct CameraControl {
  std::uint32_t id;
  std::string name;
  std::int32_t minimum, maximum, value;
};

struct V4l2Stats {
  std::uint32_t frames = 0, dropped = 0, error_buffers = 0, reopens = 0, interrupted = 0;
};

class V4l2Camera final : public Camera {
 public:
  V4l2Camera(Syscalls& sys, const V4l2Settings& settings);
  ~V4l2Camera() override;
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;

  // Opens, configures and starts streaming. False with `error()` set.
  bool open();
  void close();
  bool is_open() const { return fd_ >= 0; }

  // deadline_us is on CLOCK_MONOTONIC (Syscalls::monotonic_us).
  CameraStatus next_frame(std::int64_t deadline_us, Frame& out) override;

  const Error& error() const { return error_; }  // file: the device
  const V4l2Stats& stats() const { return stats_; }
  std::string driver() const { return driver_; }
  int width() const { return width_; }
  int height() const { return height_; }
  int bytes_per_line() const { return bytes_per_line_; }
  std::uint32_t image_size() const { return image_size_; }
  double frame_interval_s() const { return interval_s_; }
  // The controls the camera offers (VIDIOC_QUERYCTRL), with their values.
  std::vector<CameraControl> controls();

 private:
  struct Buffer {
    void* data = nullptr;
    std::size_t length = 0;
  };
  int xioctl(unsigned long request, void* arg);  // retries EINTR
  bool fail(const std::string& what);
  bool set_control(std::uint32_t id, std::int32_t value, const char* name);
  void device_lost(const char* why);

  Syscalls& sys_;
  V4l2Settings settings_;
  int fd_ = -1;
  std::vector<Buffer> buffers_;
  int held_ = -1;  // index of the buffer lent to the caller, re-queued on the next call
  Error error_;
  std::string driver_;
  int width_ = 0, height_ = 0, bytes_per_line_ = 0;
  std::uint32_t image_size_ = 0;
  double interval_s_ = 0;
  std::int64_t last_sequence_ = -1;
  std::int64_t reopen_at_us_ = 0, backoff_us_ = 0;
  V4l2Stats stats_;
};

}  // namespace korevo::hal
