#pragma once
// The camera, as the controller sees it: YUV420 frames with their capture
// time and sequence number. Implementations: V4L2 on the robot, the simulated
// camera on the desktop (desktop/), test cameras in tests/.
#include <cstddef>
#include <cstdint>

namespace korevo::hal {

struct Frame {
  const std::uint8_t* data = nullptr;  // V4L2_PIX_FMT_YUV420: Y plane, then Cb, then Cr
  std::size_t size = 0;                // bytes in the buffer
  int width = 0, height = 0;
  int bytes_per_line = 0;       // the Y plane's stride
  std::int64_t capture_us = 0;  // robot time of the capture (Clock::now_us's time base)
  std::uint32_t sequence = 0;   // the driver's frame counter; gaps are dropped frames
};

enum class CameraStatus : std::uint8_t {
  Ok,
  Timeout,  // no newer frame before the deadline
  Fault,    // the device failed; the implementation may recover later
};

class Camera {
 public:
  virtual ~Camera() = default;
  // The newest frame captured at or before now whose sequence is newer than
  // the last one returned, waiting for one until `deadline_us` if there is
  // none yet. Never a frame from the future. The data stays valid until the
  // next call.
  virtual CameraStatus next_frame(std::int64_t deadline_us, Frame& out) = 0;
};

}  // namespace korevo::hal
