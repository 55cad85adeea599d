#pragma once
// The camera's frame format: V4L2_PIX_FMT_YUV420 ('YU12'), planar: the Y plane
// (bytes_per_line bytes a row), then Cb, then Cr, each half width and half
// height with half the stride. The controller reads the Y plane only.
#include <cstddef>
#include <cstdint>

namespace korevo {

struct Yuv420Frame {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;  // bytes in the buffer (the driver's bytesused)
  int width = 0, height = 0;
  int bytes_per_line = 0;  // the Y plane's stride, as the driver reports it
};

// Bytes a frame of this geometry needs: Y plane plus both chroma planes.
constexpr std::size_t yuv420_bytes(int /*width*/, int height, int bytes_per_line) {
  const std::size_t y = static_cast<std::size_t>(bytes_per_line) * height;
  const std::size_t c = static_cast<std::size_t>(bytes_per_line / 2) * ((height + 1) / 2);
  return y + 2 * c;
}

// A frame is usable when its geometry is sane and the buffer holds all planes.
constexpr bool yuv420_valid(const Yuv420Frame& f) {
  return f.data != nullptr && f.width > 0 && f.height > 0 && f.width % 2 == 0 && f.height % 2 == 0 &&
         f.bytes_per_line >= f.width && f.size >= yuv420_bytes(f.width, f.height, f.bytes_per_line);
}

}  // namespace korevo
