#include "korevo/desktop/image_file.hpp"

#include <cstring>
#include <opencv2/imgcodecs.hpp>

#include "image_write.hpp"
#include "korevo/files/core_files.hpp"
#include "korevo/files/file_read.hpp"

namespace korevo::desktop {
namespace {
// Images korevo reads are camera frames: the PGM reader's limits, for PNG too.
constexpr std::uint32_t kMaxImageSide = 4096;
constexpr std::size_t kMaxImageFileBytes = std::size_t{64} << 20;

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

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
  const cv::Mat m =
      cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, bytes.data()), cv::IMREAD_GRAYSCALE);
  if (m.empty()) {
    err = Error{path, 0, 0, "a damaged PNG"};
    return false;
  }
  out.width = m.cols;
  out.height = m.rows;
  out.pixels.resize(static_cast<std::size_t>(m.cols) * m.rows);
  for (int y = 0; y < m.rows; ++y)
    std::copy(m.ptr<std::uint8_t>(y), m.ptr<std::uint8_t>(y) + m.cols, out.pixels.begin() + y * m.cols);
  return true;
}

bool save_gray_png(const std::string& path, const GrayImage& img, Error& err) {
  const cv::Mat m(img.height, img.width, CV_8UC1, const_cast<std::uint8_t*>(img.pixels.data()));
  return write_image(path, m, err);
}

}  // namespace korevo::desktop
