#pragma once
// An image encoded by OpenCV in the format its name's extension says, then
// written by the one output rule (korevo/files/file_write.hpp).
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "korevo/core/error.hpp"
#include "korevo/files/file_write.hpp"

namespace korevo::desktop {

inline bool write_image(const std::string& path, const cv::Mat& image, Error& err) {
  const std::size_t dot = path.rfind('.'), slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) {
    err = Error{path, 0, 0, "no extension to name the image format (.png, .pgm, ...)"};
    return false;
  }
  std::vector<std::uint8_t> bytes;
  try {
    if (!cv::imencode(path.substr(dot), image, bytes)) {
      err = Error{path, 0, 0, "cannot encode an image as " + path.substr(dot)};
      return false;
    }
  } catch (const cv::Exception& e) {
    err = Error{path, 0, 0, std::string("cannot encode the image: ") + e.what()};
    return false;
  }
  return files::write_file(path, std::string(bytes.begin(), bytes.end()), err);
}

}  // namespace korevo::desktop
