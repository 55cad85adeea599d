#pragma once
// An image written in the format its name's extension says (.png through
// libpng, .pgm as binary PGM), by the one output rule
// (korevo/files/file_write.hpp). The image is an OpenCV matrix of 8-bit
// gray (CV_8UC1) or blue-green-red (CV_8UC3) pixels, as korevo draws them.
#include <opencv2/core.hpp>
#include <string>

#include "korevo/core/error.hpp"

namespace korevo::desktop {

bool write_image(const std::string& path, const cv::Mat& image, Error& err);

}  // namespace korevo::desktop
