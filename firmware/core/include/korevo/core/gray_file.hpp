#pragma once
// Gray image files as the robot reads them: binary PGM (P5, 8-bit) and raw
// YUV420 frames (the Y plane). Small on purpose: the robot program carries no
// image library. The desktop reads these two formats with the same code, so
// both sides see the same pixels.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "korevo/core/error.hpp"

namespace korevo {

struct GrayImage {  // an 8-bit gray image
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // width * height, row-major
};

// A P5 PGM's bytes, or (`path` ending in .yuv) a YUV420 frame of yuv_width x
// yuv_height, keeping its Y plane. On failure err names `path` and the
// reason. (From disk: korevo/files/core_files.hpp, files::read_gray_file.)
bool parse_gray_file(std::string_view bytes, const std::string& path, int yuv_width, int yuv_height, GrayImage& out,
                     Error& err);

}  // namespace korevo
