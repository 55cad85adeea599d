// korevo compare-frames' measures: frames made from the twin's own with a
// known brightness offset, noise and blur must be recognised as such.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "korevo/core/random.hpp"
#include "korevo/desktop/planar_camera.hpp"
#include "korevo/desktop/frame_comparison.hpp"
#include "korevo/desktop/run.hpp"

namespace korevo::desktop {
namespace {

TEST(FrameComparison, RecoversAKnownOffsetNoiseAndBlur) {
  const Scenario sn = make_scenario(2, 0);
  CameraGeometry geometry;
  auto camera = std::make_unique<PlanarCamera>(sn.world, geometry);
  ViewSettings view;
  view.background_gray = 0;
  const std::vector<GrayImage> twin = render_line_views(sn.world, *camera, view, 20, 5);
  // "The robot": the same views 20 levels brighter, blurred (sigma 1.5) and
  // with Gaussian noise of sd 3.
  std::vector<GrayImage> robot;
  Rng rng = Rng::derive(11, 0);
  for (const GrayImage& g : twin) {
    GrayImage r = g;
    cv::Mat src(g.height, g.width, CV_8UC1, const_cast<std::uint8_t*>(g.pixels.data())), blurred;
    cv::GaussianBlur(src, blurred, cv::Size(0, 0), 1.5);
    for (int i = 0; i < g.width * g.height; ++i) {
      const double u1 = (static_cast<double>(rng.next() % 1000000) + 0.5) / 1e6;
      const double u2 = static_cast<double>(rng.next() % 1000000) / 1e6;
      const double n = 3 * std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
      r.pixels[i] = static_cast<std::uint8_t>(std::clamp(std::lround(blurred.data[i] + 20 + n), 0L, 255L));
    }
    robot.push_back(std::move(r));
  }
  const FrameComparison c = compare_frames(robot, twin, sn.world.config);
  EXPECT_NEAR(c.robot.floor - c.twin.floor, 20, 2);
  EXPECT_NEAR(c.floor_gray, sn.world.config.floor_gray + 20, 2);
  EXPECT_GT(c.twin.line_share, 0.002) << "the views see the line";
  EXPECT_NEAR(c.camera_noise_sd, 3, 1.0);
  EXPECT_LT(c.robot.sharpness, c.twin.sharpness);
  EXPECT_NEAR(c.blur_sigma, 1.5, 0.5);
  // The twin against itself: nothing to change.
  const FrameComparison same = compare_frames(twin, twin, sn.world.config);
  EXPECT_EQ(same.floor_gray, sn.world.config.floor_gray);
  EXPECT_EQ(same.line_gray, sn.world.config.line_gray);
  EXPECT_EQ(same.blur_sigma, 0);
  EXPECT_EQ(same.camera_noise_sd, 0);
}

}  // namespace
}  // namespace korevo::desktop
