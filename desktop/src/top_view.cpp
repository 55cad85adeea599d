#include "korevo/desktop/top_view.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <opencv2/imgproc.hpp>

#include "image_write.hpp"

namespace korevo::desktop {
namespace {

// What each mark is, in a box at the top left: the line as the floor shows
// it, the segments visited (with their count), the path, the start.
void draw_legend(cv::Mat& img, const std::vector<bool>& visited, int segments) {
  int count = 0;
  for (const bool v : visited) count += v;
  const std::string visited_text =
      "visited segment (" + std::to_string(count) + " of " + std::to_string(segments) + ")";
  const struct {
    std::string text;
    cv::Scalar colour;
    bool disc;
  } rows[] = {{"line", cv::Scalar(20, 20, 20), false},
              {visited_text, cv::Scalar(40, 200, 40), false},
              {"robot's path", cv::Scalar(30, 30, 220), false},
              {"start and heading", cv::Scalar(220, 80, 20), true}};
  const int font = cv::FONT_HERSHEY_SIMPLEX, row_h = 16, x0 = 6, y0 = 6;
  const double scale = 0.4;
  int width = 0;
  for (const auto& r : rows) width = std::max(width, cv::getTextSize(r.text, font, scale, 1, nullptr).width);
  cv::rectangle(img, cv::Rect(x0, y0, width + 40, row_h * 4 + 8), cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(img, cv::Rect(x0, y0, width + 40, row_h * 4 + 8), cv::Scalar(120, 120, 120), 1);
  for (int k = 0; k < 4; ++k) {
    const int y = y0 + 4 + row_h * k + row_h / 2;
    if (rows[k].disc)
      cv::circle(img, cv::Point(x0 + 14, y), 4, rows[k].colour, cv::FILLED, cv::LINE_AA);
    else
      cv::line(img, cv::Point(x0 + 6, y), cv::Point(x0 + 24, y), rows[k].colour, k == 2 ? 1 : 3, cv::LINE_AA);
    cv::putText(img, rows[k].text, cv::Point(x0 + 32, y + 4), font, scale, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
}

}  // namespace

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
  draw_legend(img, visited, static_cast<int>(visited.size()));
  return write_image(path, img, err);
}

}  // namespace korevo::desktop
