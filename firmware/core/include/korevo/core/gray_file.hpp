#pragma once
// Gray image files as the robot reads them: binary PGM (P5, 8-bit) and raw
// YUV420 frames (the Y plane). Small on purpose: the robot program carries no
// image library. The desktop reads these two formats with the same code, so
// both sides see the same pixels.
#include <cstdint>
#include <string>
#include <vector>

#include "korevo/core/error.hpp"

namespace korevo {

struct GrayImage {  // an 8-bit gray image
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // width * height, row-major
};

// Reads a P5 PGM, or (name ending in .yuv) a YUV420 frame of yuv_width x
// yuv_height, keeping its Y plane. On failure err names the file and the reason.
bool read_gray_file(const std::string& path, int yuv_width, int yuv_height, GrayImage& out, Error& err);

}  // namespace korevo
