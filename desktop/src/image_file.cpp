#include "korevo/desktop/image_file.hpp"

#include <opencv2/imgcodecs.hpp>

namespace korevo::desktop {
namespace {
bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

bool load_gray_image(const std::string& path, int yuv_width, int yuv_height, GrayImage& out, std::string& err) {
  if (ends_with(path, ".yuv") || ends_with(path, ".pgm")) return read_gray_file(path, yuv_width, yuv_height, out, err);
  const cv::Mat m = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (m.empty()) return err = path + ": cannot read as an image (PGM, PNG or .yuv expected)", false;
  out.width = m.cols;
  out.height = m.rows;
  out.pixels.resize(static_cast<std::size_t>(m.cols) * m.rows);
  for (int y = 0; y < m.rows; ++y)
    std::copy(m.ptr<std::uint8_t>(y), m.ptr<std::uint8_t>(y) + m.cols, out.pixels.begin() + y * m.cols);
  return true;
}

bool save_gray_png(const std::string& path, const GrayImage& img, std::string& err) {
  const cv::Mat m(img.height, img.width, CV_8UC1, const_cast<std::uint8_t*>(img.pixels.data()));
  if (!cv::imwrite(path, m)) return err = path + ": cannot write", false;
  return true;
}

}  // namespace korevo::desktop
