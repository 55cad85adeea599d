#pragma once
// Gray images from and to files for the desktop commands. Binary PGM and raw
// .yuv YUV420 frames go through the robot's own reader
// (korevo/core/gray_file.hpp), so that `korevo eval` and `korevo-robot eval`
// see the same pixels; PNG goes through libpng (colour converted to gray by
// libpng). A run's camera view is written as an animated GIF (giflib): 256
// gray levels, so every frame is kept exactly, and it plays in any browser.
#include <cstdint>
#include <string>

#include "korevo/core/gray_file.hpp"

struct GifFileType;  // giflib's

namespace korevo::desktop {

using korevo::GrayImage;

// `yuv_width` x `yuv_height` is the frame size assumed for .yuv files.
bool load_gray_image(const std::string& path, int yuv_width, int yuv_height, GrayImage& out, Error& err);
// Writes an 8-bit gray image as .png or .pgm, as the name's extension says.
bool save_gray_png(const std::string& path, const GrayImage& img, Error& err);

// Frames of one size into an animated GIF that loops, each shown 1 / fps
// seconds (in the format's hundredths, rounded so that they add up). The
// file is a draft until finish() puts it in place by the one output rule; a
// writer destroyed unfinished removes its draft.
class GrayAnimation {
 public:
  GrayAnimation() = default;
  GrayAnimation(const GrayAnimation&) = delete;
  GrayAnimation& operator=(const GrayAnimation&) = delete;
  ~GrayAnimation();

  bool open(const std::string& path, int width, int height, double fps, Error& err);
  // width x height bytes, row by row.
  bool add_frame(const std::uint8_t* gray, Error& err);
  bool finish(Error& err);
  int frames() const { return frames_; }

 private:
  bool fail(int gif_error, const std::string& what, Error& err);

  GifFileType* gif_ = nullptr;
  std::string path_, draft_;
  int width_ = 0, height_ = 0, frames_ = 0;
  double fps_ = 30;
};

}  // namespace korevo::desktop
