// The planar camera against the geometry it models: the horizon row, the
// ground point of the optical axis, fog by depth, YUV420 output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "korevo/core/random.hpp"
#include "korevo/core/yuv420.hpp"
#include "korevo/desktop/planar_camera.hpp"
#include "test_worlds.hpp"

namespace korevo::desktop {
namespace {

using test::straight_line_world;

constexpr double kTilt = 12.0, kHeight = 0.10;

TEST(PlanarCamera, HorizonRowMatchesTheTilt) {
  const World w = straight_line_world();
  const PlanarCamera cam(w, CameraGeometry{160, 120, kHeight, kTilt, 50.0, 0.0});
  ViewSettings view;
  view.background_gray = 0;
  std::vector<std::uint8_t> img(160 * 120);
  cam.render_gray(Pose{0, -1.5, M_PI / 2}, view, img.data());
  // Rows whose ray points at or above the horizon: v + 0.5 - 60 <= -f tan(tilt).
  const double f = 80 / std::tan(25 * M_PI / 180);
  const int horizon = static_cast<int>(std::floor(60 - 0.5 - f * std::tan(kTilt * M_PI / 180)));  // last sky row
  ASSERT_EQ(horizon, 23);
  for (int u = 0; u < 160; ++u) {
    for (int v = 0; v <= horizon; ++v) ASSERT_EQ(img[v * 160 + u], 0) << u << "," << v;
    // Just below the horizon the floor is farther than its edge (4 m ahead):
    // still background. Row 30 looks 1.05 m ahead: floor.
    EXPECT_EQ(img[(horizon + 1) * 160 + u], 0) << u;
    EXPECT_GT(img[30 * 160 + u], 50) << u;
  }
}

TEST(PlanarCamera, TheOpticalAxisMeetsTheFloorWhereGeometrySays) {
  const World w = straight_line_world();
  const PlanarCamera cam(w, CameraGeometry{160, 120, kHeight, kTilt, 50.0, 0.0});
  const ViewSettings view;
  std::vector<std::uint8_t> img(160 * 120);
  // Facing north, the axis meets the floor h / tan(tilt) ahead; the line is there.
  const double ahead = kHeight / std::tan(kTilt * M_PI / 180);
  cam.render_gray(Pose{0.3, -ahead, M_PI / 2}, view, img.data());
  // The 2 cm line spans about two rows there: the darkest of rows 58..62.
  int darkest = 255;
  for (int v = 58; v <= 62; ++v) darkest = std::min<int>(darkest, img[v * 160 + 80]);
  EXPECT_LT(darkest, 60);               // on the line
  EXPECT_GT(img[119 * 160 + 80], 190);  // clear floor in front of the robot
  cam.render_gray(Pose{0.3, -ahead - 0.15, M_PI / 2}, view, img.data());
  EXPECT_GT(img[60 * 160 + 80], 190);  // 15 cm further back: floor at the centre
}

TEST(PlanarCamera, FogBlendsTowardsTheBackgroundWithDepth) {
  const World w = straight_line_world();
  const PlanarCamera cam(w, CameraGeometry{160, 120, kHeight, kTilt, 50.0, 0.0});
  ViewSettings clear, fog;
  clear.background_gray = fog.background_gray = 0;
  fog.fog = true;
  std::vector<std::uint8_t> a(160 * 120), b(160 * 120);
  const Pose pose{0.5, -1.5, M_PI / 2};
  cam.render_gray(pose, clear, a.data());
  cam.render_gray(pose, fog, b.data());
  EXPECT_EQ(a[119 * 160 + 80], b[119 * 160 + 80]);    // nearer than fog_start
  EXPECT_LT(b[30 * 160 + 80], a[30 * 160 + 80] / 2);  // far: mostly background
  EXPECT_LT(b[30 * 160 + 80], b[80 * 160 + 80]);
}

TEST(PlanarCamera, FramesAreYuv420WithVideoRangeLuma) {
  const World w = straight_line_world();
  PlanarCamera cam(w, CameraGeometry{});
  std::vector<std::uint8_t> gray(160 * 120), frame(yuv420_bytes(160, 120, 160));
  const Pose pose{0, -0.5, M_PI / 2};
  cam.render_gray(pose, {}, gray.data());
  cam.render_yuv420(pose, {}, frame.data());
  for (int i = 0; i < 160 * 120; ++i) ASSERT_EQ(frame[i], bt601_luma(gray[i]));
  for (std::size_t i = 160 * 120; i < frame.size(); ++i) ASSERT_EQ(frame[i], 128);
  EXPECT_EQ(bt601_luma(0), 16);
  EXPECT_EQ(bt601_luma(255), 235);
}

}  // namespace
}  // namespace korevo::desktop

namespace korevo::desktop {
namespace {

// The vector row kernel and the portable one give the same frames, bit for
// bit, so results do not depend on the processor's instruction set. Half
// the poses stand on the line, looking along it or across it, where the
// vector kernel's uniform stretches end.
TEST(PlanarCamera, FastestAndPortableKernelsAgreeBitForBit) {
  const World w = generate_world(6);
  const PlanarCamera fast(w, CameraGeometry{}), portable(w, CameraGeometry{}, 200, PlanarCamera::Kernel::Portable);
  std::vector<std::uint8_t> a(160 * 120), b(160 * 120);
  Rng rng(8);
  for (int k = 0; k < 400; ++k) {
    Pose pose{-2.6 + 5.2 * rng.unit(), -2.6 + 5.2 * rng.unit(), 2 * M_PI * rng.unit()};
    if (k % 2 == 1) {
      const Vec2& on = w.polyline[static_cast<std::size_t>(rng.unit() * static_cast<double>(w.polyline.size() - 1))];
      pose.x = on.x() + 0.05 * (rng.unit() - 0.5);
      pose.y = on.y() + 0.05 * (rng.unit() - 0.5);
    }
    ViewSettings view;
    view.fog = k % 2 == 1;
    view.background_gray = k % 3 == 0 ? 0 : 255;
    fast.render_gray(pose, view, a.data());
    portable.render_gray(pose, view, b.data());
    ASSERT_EQ(a, b) << "pose " << k;
  }
}

// The frames themselves, pinned: a digest of 400 views over the floor, its
// edges and beyond it, with and without fog, so that a faster camera is
// proven to draw the same pixels (every evolution result depends on them).
TEST(PlanarCamera, FramesAreThePinnedOnes) {
  const World w = generate_world(6);
  for (const auto kernel : {PlanarCamera::Kernel::Fastest, PlanarCamera::Kernel::Portable}) {
    const PlanarCamera camera(w, CameraGeometry{}, 200, kernel);
    std::vector<std::uint8_t> frame(160 * 120);
    Rng rng(9);
    std::uint64_t digest = 14695981039346656037ull;  // FNV-1a over every frame's bytes
    for (int k = 0; k < 400; ++k) {
      Pose pose{-3.0 + 6.0 * rng.unit(), -3.0 + 6.0 * rng.unit(), 2 * M_PI * rng.unit()};
      if (k % 4 == 1) {  // on the line, where the texels change
        const Vec2& on = w.polyline[static_cast<std::size_t>(rng.unit() * static_cast<double>(w.polyline.size() - 1))];
        pose.x = on.x();
        pose.y = on.y();
      }
      ViewSettings view;
      view.fog = k % 2 == 1;
      view.background_gray = k % 3 == 0 ? 0 : (k % 3 == 1 ? 128 : 255);
      camera.render_gray(pose, view, frame.data());
      for (const std::uint8_t b : frame) digest = (digest ^ b) * 1099511628211ull;
    }
    EXPECT_EQ(digest, 16689714651530663351ull) << "kernel " << static_cast<int>(kernel);
  }
}

}  // namespace
}  // namespace korevo::desktop
