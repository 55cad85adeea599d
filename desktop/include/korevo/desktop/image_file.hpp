#pragma once
// Gray images from files for the desktop commands: PGM, PNG or any format
// OpenCV reads (converted to gray), or a raw .yuv YUV420 frame (its Y plane).
#include <cstdint>
#include <string>
#include <vector>

namespace korevo::desktop {

struct GrayImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // row-major, width * height
};

// `yuv_width` x `yuv_height` is the frame size assumed for .yuv files.
bool load_gray_image(const std::string& path, int yuv_width, int yuv_height, GrayImage& out, std::string& err);
bool save_gray_png(const std::string& path, const GrayImage& img, std::string& err);

}  // namespace korevo::desktop
