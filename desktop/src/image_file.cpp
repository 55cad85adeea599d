#include "korevo/desktop/image_file.hpp"

#include <gif_lib.h>
#include <png.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "image_write.hpp"
#include "korevo/files/core_files.hpp"
#include "korevo/files/file_read.hpp"
#include "korevo/files/file_write.hpp"

namespace korevo::desktop {
namespace {
// Images korevo reads are camera frames: the PGM reader's limits, for PNG too.
constexpr std::uint32_t kMaxImageSide = 4096;
constexpr std::size_t kMaxImageFileBytes = std::size_t{64} << 20;

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool encode_png(const cv::Mat& image, std::string& bytes, std::string& why) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.cols);
  png.height = static_cast<png_uint_32>(image.rows);
  png.format = image.channels() == 3 ? PNG_FORMAT_BGR : PNG_FORMAT_GRAY;
  const auto stride = static_cast<png_int_32>(image.step[0]);
  png_alloc_size_t size = 0;  // the first call measures, the second writes
  if (png_image_write_to_memory(&png, nullptr, &size, 0, image.data, stride, nullptr)) {
    bytes.resize(size);
    if (png_image_write_to_memory(&png, bytes.data(), &size, 0, image.data, stride, nullptr)) {
      bytes.resize(size);
      return true;
    }
  }
  why = png.message;
  png_image_free(&png);
  return false;
}

}  // namespace

bool write_image(const std::string& path, const cv::Mat& image, Error& err) {
  const bool gray = image.type() == CV_8UC1;
  if (!gray && image.type() != CV_8UC3) {
    err = Error{path, 0, 0, "an image of 8-bit gray or colour pixels is written, not this one"};
    return false;
  }
  std::string bytes;
  if (ends_with(path, ".png")) {
    std::string why;
    if (!encode_png(image, bytes, why)) {
      err = Error{path, 0, 0, "cannot encode the image as PNG: " + why};
      return false;
    }
  } else if (ends_with(path, ".pgm") && gray) {
    bytes = "P5\n" + std::to_string(image.cols) + " " + std::to_string(image.rows) + "\n255\n";
    for (int y = 0; y < image.rows; ++y)
      bytes.append(reinterpret_cast<const char*>(image.ptr<std::uint8_t>(y)), static_cast<std::size_t>(image.cols));
  } else {
    err = Error{path, 0, 0, gray ? "a gray image is written as .png or .pgm" : "a colour image is written as .png"};
    return false;
  }
  return files::write_file(path, bytes, err);
}

bool load_gray_image(const std::string& path, int yuv_width, int yuv_height, GrayImage& out, Error& err) {
  if (ends_with(path, ".yuv") || ends_with(path, ".pgm"))
    return files::read_gray_file(path, yuv_width, yuv_height, out, err);
  // A PNG's size is read from its header before anything is decoded: a
  // small file can claim 20000x20000 pixels (800 MB decoded).
  std::string bytes;
  if (!files::read_file_bounded(path, kMaxImageFileBytes, "an image file", bytes, err)) return false;
  static constexpr unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() < 24 || std::memcmp(bytes.data(), kPng, 8) != 0 || bytes.compare(12, 4, "IHDR") != 0) {
    err = Error{path, 0, 0, "not a PNG, binary PGM (.pgm) or YUV420 frame (.yuv)"};
    return false;
  }
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 4; ++k) v = v << 8 | static_cast<unsigned char>(bytes[at + k]);
    return v;
  };
  const std::uint32_t w = be32(16), h = be32(20);
  if (w < 1 || h < 1 || w > kMaxImageSide || h > kMaxImageSide) {
    err = Error{path, 0, 0,
                "a PNG of " + std::to_string(w) + "x" + std::to_string(h) + " pixels (at most " +
                    std::to_string(kMaxImageSide) + "x" + std::to_string(kMaxImageSide) + ")"};
    return false;
  }
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_memory(&png, bytes.data(), bytes.size())) {
    png.format = PNG_FORMAT_GRAY;
    out.width = static_cast<int>(png.width);
    out.height = static_cast<int>(png.height);
    out.pixels.assign(PNG_IMAGE_SIZE(png), 0);
    if (png_image_finish_read(&png, nullptr, out.pixels.data(), 0, nullptr)) return true;
  }
  err = Error{path, 0, 0, std::string("a damaged PNG (") + png.message + ")"};
  png_image_free(&png);
  return false;
}

bool save_gray_png(const std::string& path, const GrayImage& img, Error& err) {
  const cv::Mat m(img.height, img.width, CV_8UC1, const_cast<std::uint8_t*>(img.pixels.data()));
  return write_image(path, m, err);
}

GrayAnimation::~GrayAnimation() {
  if (!gif_) return;
  int ignored = 0;
  EGifCloseFile(gif_, &ignored);
  std::remove(draft_.c_str());
}

bool GrayAnimation::fail(int gif_error, const std::string& what, Error& err) {
  const char* why = GifErrorString(gif_error);
  err = Error{path_, 0, 0, what + (why ? std::string(": ") + why : std::string())};
  return false;
}

bool GrayAnimation::open(const std::string& path, int width, int height, double fps, Error& err) {
  path_ = path;
  if (gif_) return fail(0, "the animation is open already", err);
  if (width < 1 || height < 1 || width > 65535 || height > 65535 || !(fps > 0 && fps <= 1000))
    return fail(0,
                "an animation of " + std::to_string(width) + "x" + std::to_string(height) + " at " +
                    std::to_string(fps) + " frames a second (1 to 65535 pixels a side, 0 to 1000 a second)",
                err);
  draft_ = files::temporary_name(path);
  int gif_error = 0;
  gif_ = EGifOpenFileName(draft_.c_str(), false, &gif_error);
  if (!gif_) return fail(gif_error, "cannot open the animation's draft " + draft_, err);
  width_ = width, height_ = height, fps_ = fps, frames_ = 0;
  EGifSetGifVersion(gif_, true);  // GIF89a: frame delays and looping
  GifColorType grays[256];
  for (int k = 0; k < 256; ++k) grays[k] = GifColorType{GifByteType(k), GifByteType(k), GifByteType(k)};
  ColorMapObject* palette = GifMakeMapObject(256, grays);
  const bool ok = palette && EGifPutScreenDesc(gif_, width, height, 8, 0, palette) == GIF_OK;
  GifFreeMapObject(palette);
  // The NETSCAPE2.0 application extension: loop for ever.
  static const GifByteType kLoop[] = {1, 0, 0};
  if (!ok || EGifPutExtensionLeader(gif_, APPLICATION_EXT_FUNC_CODE) != GIF_OK ||
      EGifPutExtensionBlock(gif_, 11, "NETSCAPE2.0") != GIF_OK || EGifPutExtensionBlock(gif_, 3, kLoop) != GIF_OK ||
      EGifPutExtensionTrailer(gif_) != GIF_OK)
    return fail(gif_->Error, "cannot write the animation's header", err);
  return true;
}

bool GrayAnimation::add_frame(const std::uint8_t* gray, Error& err) {
  if (!gif_) return fail(0, "the animation is not open", err);
  // Frame k ends at round(100 (k + 1) / fps) hundredths.
  const auto end = [&](int k) { return static_cast<int>(std::lround(100.0 * k / fps_)); };
  GraphicsControlBlock gcb{};
  gcb.DisposalMode = DISPOSAL_UNSPECIFIED;
  gcb.DelayTime = end(frames_ + 1) - end(frames_);
  gcb.TransparentColor = NO_TRANSPARENT_COLOR;
  GifByteType extension[4];
  const auto length = static_cast<int>(EGifGCBToExtension(&gcb, extension));
  if (EGifPutExtension(gif_, GRAPHICS_EXT_FUNC_CODE, length, extension) != GIF_OK ||
      EGifPutImageDesc(gif_, 0, 0, width_, height_, false, nullptr) != GIF_OK)
    return fail(gif_->Error, "cannot write frame " + std::to_string(frames_ + 1), err);
  std::vector<GifPixelType> row(static_cast<std::size_t>(width_));
  for (int y = 0; y < height_; ++y) {
    std::memcpy(row.data(), gray + static_cast<std::size_t>(y) * width_, row.size());
    if (EGifPutLine(gif_, row.data(), width_) != GIF_OK)
      return fail(gif_->Error, "cannot write frame " + std::to_string(frames_ + 1), err);
  }
  ++frames_;
  return true;
}

bool GrayAnimation::finish(Error& err) {
  if (!gif_) return fail(0, "the animation is not open", err);
  int gif_error = 0;
  const int closed = EGifCloseFile(gif_, &gif_error);
  gif_ = nullptr;
  if (closed != GIF_OK) {
    std::remove(draft_.c_str());
    return fail(gif_error, "cannot finish the animation", err);
  }
  return files::install_file(draft_, path_, err);
}

}  // namespace korevo::desktop
