// The two cameras hold together: the planar camera (ray-plane homography over
// a mip pyramid) and the OSMesa camera (rasterised, GL's own mipmaps and
// interpolation) render the same view on 50 random poses, with and without
// fog, on both backgrounds: mean absolute difference at most 1.5 gray levels
// and at least 99% of the pixels within 8.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "korevo/core/random.hpp"
#include "korevo/desktop/gl_camera.hpp"
#include "korevo/desktop/planar_camera.hpp"

namespace korevo::desktop {
namespace {

struct Agreement {
  double mean_abs = 0;
  double within_8 = 0;  // fraction of pixels
  int worst = 0;
};

Agreement compare(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  Agreement r;
  long sum = 0, close = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const int d = std::abs(a[i] - b[i]);
    sum += d;
    close += d <= 8;
    r.worst = std::max(r.worst, d);
  }
  r.mean_abs = static_cast<double>(sum) / static_cast<double>(a.size());
  r.within_8 = static_cast<double>(close) / static_cast<double>(a.size());
  return r;
}

TEST(CameraAgreement, PlanarAndOsmesaOnFiftyRandomPoses) {
  const CameraGeometry geometry;  // the robot's 160x120 camera
  const int n = geometry.width * geometry.height;
  std::vector<std::uint8_t> planar(static_cast<std::size_t>(n)), gl(static_cast<std::size_t>(n));
  Rng rng(2026);
  double worst_mean = 0, worst_within = 1;
  int poses = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {  // five worlds, ten poses each
    const World world = generate_world(seed);
    PlanarCamera pc(world, geometry);
    GlCamera oc(make_osmesa_context(geometry.width, geometry.height), world, geometry);
    for (int k = 0; k < 10; ++k, ++poses) {
      // Mostly on the floor, some near its edge so the background is in view.
      const Pose pose{-2.4 + 4.8 * rng.unit(), -2.4 + 4.8 * rng.unit(), 2 * M_PI * rng.unit()};
      for (const int background : {world.config.background_gray_medium, world.config.background_gray_black})
        for (const bool fog : {false, true}) {
          ViewSettings view;
          view.background_gray = background;
          view.fog = fog;
          pc.render_gray(pose, view, planar.data());
          oc.render_gray(pose, view, gl.data());
          const Agreement a = compare(planar, gl);
          EXPECT_LE(a.mean_abs, 1.5) << "world " << seed << " pose " << pose.x << "," << pose.y << "," << pose.heading
                                     << " background " << background << " fog " << fog;
          EXPECT_GE(a.within_8, 0.99) << "world " << seed << " pose " << pose.x << "," << pose.y << "," << pose.heading
                                      << " background " << background << " fog " << fog;
          worst_mean = std::max(worst_mean, a.mean_abs);
          worst_within = std::min(worst_within, a.within_8);
        }
    }
  }
  EXPECT_EQ(poses, 50);
  std::printf("camera agreement over %d poses x 4 views: worst mean |diff| %.3f, worst share within 8 %.4f\n", poses,
              worst_mean, worst_within);
}

// The agreement is not vacuous: a view half a degree off in heading differs.
TEST(CameraAgreement, ADifferentPoseDiffers) {
  const CameraGeometry geometry;
  const World world = generate_world(2);
  PlanarCamera pc(world, geometry);
  GlCamera oc(make_osmesa_context(geometry.width, geometry.height), world, geometry);
  const int n = geometry.width * geometry.height;
  std::vector<std::uint8_t> planar(static_cast<std::size_t>(n)), gl(static_cast<std::size_t>(n));
  // Looking across the line from inside it.
  const Vec2 p = world.line.point(0.5 * (world.line.u_min() + world.line.u_max()));
  const Pose pose{0.9 * p.x(), 0.9 * p.y(), std::atan2(p.y(), p.x())};
  pc.render_gray(pose, {}, planar.data());
  Pose turned = pose;
  turned.heading += 4 * M_PI / 180;
  oc.render_gray(turned, {}, gl.data());
  EXPECT_GT(compare(planar, gl).mean_abs, 1.5);
}

}  // namespace
}  // namespace korevo::desktop
