#pragma once
// Gray images for `korevo-robot eval`: binary PGM (P5, 8-bit) and raw YUV420
// frames. Small on purpose: the robot program carries no image library.
#include <cstdint>
#include <string>
#include <vector>

namespace korevo::robot {

struct GrayImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // width * height, row-major
};

// Reads a P5 PGM, or a .yuv YUV420 frame of width x height (its Y plane).
bool read_gray_image(const std::string& path, int yuv_width, int yuv_height, GrayImage& out, std::string& err);

}  // namespace korevo::robot
