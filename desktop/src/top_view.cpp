#include "korevo/desktop/top_view.hpp"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "image_write.hpp"

namespace korevo::desktop {

bool save_top_view(const std::string& path, const World& world, const std::vector<bool>& visited,
                   const std::vector<TrajectoryPoint>& trajectory, const Pose& start, double ppm, Error& err) {
  const GrayImage floor = render_floor(world, ppm);
  cv::Mat gray(floor.height, floor.width, CV_8UC1, const_cast<std::uint8_t*>(floor.pixels.data()));
  cv::Mat img;
  cv::cvtColor(gray, img, cv::COLOR_GRAY2BGR);
  const double half = world.config.floor_size_m / 2;
  auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround((x + half) * ppm)), static_cast<int>(std::lround((half - y) * ppm)));
  };
  const int per = static_cast<int>((world.polyline.size() - 1) / world.config.segments);
  const int thick = std::max(2, static_cast<int>(std::lround(0.02 * ppm)));
  for (int k = 0; k < world.config.segments; ++k) {
    if (k >= static_cast<int>(visited.size()) || !visited[k]) continue;
    std::vector<cv::Point> pts;
    for (int i = k * per; i <= (k + 1) * per; ++i) pts.push_back(px(world.polyline[i].x(), world.polyline[i].y()));
    cv::polylines(img, pts, false, cv::Scalar(40, 200, 40), thick, cv::LINE_AA);
  }
  std::vector<cv::Point> path_pts;
  for (std::size_t i = 0; i < trajectory.size(); i += 5) path_pts.push_back(px(trajectory[i].x, trajectory[i].y));
  if (!trajectory.empty()) path_pts.push_back(px(trajectory.back().x, trajectory.back().y));
  if (path_pts.size() > 1) cv::polylines(img, path_pts, false, cv::Scalar(30, 30, 220), 1, cv::LINE_AA);
  const cv::Point s = px(start.x, start.y);
  const int r = std::max(3, static_cast<int>(std::lround(0.04 * ppm)));
  cv::circle(img, s, r, cv::Scalar(220, 80, 20), cv::FILLED, cv::LINE_AA);
  cv::line(img, s, px(start.x + 0.12 * std::cos(start.heading), start.y + 0.12 * std::sin(start.heading)),
           cv::Scalar(220, 80, 20), 2, cv::LINE_AA);
  return write_image(path, img, err);
}

}  // namespace korevo::desktop
