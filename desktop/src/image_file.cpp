#include "korevo/desktop/image_file.hpp"

#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>

#include "korevo/core/yuv420.hpp"

namespace korevo::desktop {

bool load_gray_image(const std::string& path, int yuv_width, int yuv_height, GrayImage& out, std::string& err) {
  if (path.size() > 4 && path.compare(path.size() - 4, 4, ".yuv") == 0) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return err = path + ": cannot open", false;
    const std::size_t need = yuv420_bytes(yuv_width, yuv_height, yuv_width);
    std::vector<std::uint8_t> b(need + 1);
    in.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(b.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    if (got != need)
      return err = path + ": a " + std::to_string(yuv_width) + "x" + std::to_string(yuv_height) +
                   " YUV420 frame has " + std::to_string(need) + " bytes, this file " +
                   (got > need ? "more" : std::to_string(got)), false;
    out.width = yuv_width;
    out.height = yuv_height;
    out.pixels.assign(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(yuv_width) * yuv_height);
    return true;
  }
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
