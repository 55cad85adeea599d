#pragma once
// Gray images from files for the desktop commands. Binary PGM and raw .yuv
// YUV420 frames go through the robot's own reader (korevo/core/gray_file.hpp),
// so that `korevo eval` and `korevo-robot eval` see the same pixels; any other
// format OpenCV reads (PNG, say) is converted to gray by OpenCV.
#include <string>

#include "korevo/core/gray_file.hpp"

namespace korevo::desktop {

using korevo::GrayImage;

// `yuv_width` x `yuv_height` is the frame size assumed for .yuv files.
bool load_gray_image(const std::string& path, int yuv_width, int yuv_height, GrayImage& out, Error& err);
// Writes an 8-bit gray image; the format follows the name's extension.
bool save_gray_png(const std::string& path, const GrayImage& img, Error& err);

}  // namespace korevo::desktop
