// NURBS evaluation, arc length and equal segments; the seeded world and its
// floor image.
#include <gtest/gtest.h>

#include <cmath>

#include "korevo/desktop/nurbs.hpp"
#include "korevo/desktop/world.hpp"

namespace korevo::desktop {
namespace {

NurbsCurve quarter_circle() {
  return NurbsCurve({Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)}, {1.0, std::sqrt(0.5), 1.0}, {0, 0, 0, 1, 1, 1}, 2);
}

TEST(Nurbs, RationalQuadraticIsAnExactCircle) {
  const NurbsCurve c = quarter_circle();
  for (int i = 0; i <= 100; ++i) EXPECT_NEAR(c.point(i / 100.0).norm(), 1.0, 1e-14);
  EXPECT_NEAR(c.length(), M_PI / 2, 1e-9);
  const Vec2 mid = c.point(c.parameter_at(M_PI / 4));
  EXPECT_NEAR(std::atan2(mid.y(), mid.x()), M_PI / 4, 1e-9);
  EXPECT_NEAR(c.length_to(c.parameter_at(0.3)), 0.3, 1e-9);
}

TEST(Nurbs, ClampedEndsAndDerivatives) {
  const NurbsCurve c = NurbsCurve::clamped_uniform({Vec2(0, 0), Vec2(1, 2), Vec2(2, -1), Vec2(3, 3), Vec2(4, 0)},
                                                   {1.0, 0.5, 2.0, 1.5, 1.0}, 3);
  EXPECT_NEAR((c.point(c.u_min()) - Vec2(0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((c.point(c.u_max()) - Vec2(4, 0)).norm(), 0, 1e-12);
  for (double u : {0.1, 0.33, 0.5, 0.77, 0.9}) {
    const double h = 1e-6;
    const Vec2 fd = (c.point(u + h) - c.point(u - h)) / (2 * h);
    EXPECT_NEAR((c.derivative(u) - fd).norm(), 0, 1e-5 * fd.norm()) << u;
  }
  EXPECT_THROW(NurbsCurve({Vec2(0, 0)}, {1.0}, {0, 0, 1, 1}, 1), std::invalid_argument);
  EXPECT_THROW(NurbsCurve::clamped_uniform({Vec2(0, 0), Vec2(1, 1)}, {1.0, -1.0}, 1), std::invalid_argument);
}

TEST(World, SegmentsHaveEqualArcLength) {
  const World w = generate_world(7);
  ASSERT_EQ(w.segment_u.size(), 201u);
  const double expected = w.line.length() / 200;
  EXPECT_GT(w.line.length(), 2.0);  // a line around the centre, metres long
  for (int k = 0; k < 200; ++k) {
    const double s = w.line.length_to(w.segment_u[k + 1]) - w.line.length_to(w.segment_u[k]);
    ASSERT_NEAR(s, expected, 1e-9 * w.line.length()) << k;
  }
}

TEST(World, IsDeterminedByItsSeedAndStaysOnTheFloor) {
  const World a = generate_world(11), b = generate_world(11), c = generate_world(12);
  EXPECT_EQ(a.polyline.size(), b.polyline.size());
  for (std::size_t i = 0; i < a.polyline.size(); ++i) ASSERT_EQ(a.polyline[i], b.polyline[i]);
  EXPECT_NE(a.polyline[10], c.polyline[10]);
  EXPECT_EQ(a.spots.size(), 60u);
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    const World w = generate_world(seed);
    for (const Vec2& p : w.polyline) ASSERT_LT(p.cwiseAbs().maxCoeff(), 2.5) << seed;
  }
}

TEST(World, FloorImageShowsTheLineAndTheSpots) {
  WorldConfig cfg;
  cfg.spot_count = 0;
  const World w = generate_world(3, cfg);
  const double ppm = 100;  // 1 cm pixels: the 2 cm line is two pixels wide
  const GrayImage img = render_floor(w, ppm);
  ASSERT_EQ(img.width, 500);
  auto at = [&](const Vec2& p) {
    const int col = static_cast<int>((p.x() + 2.5) * ppm), row = static_cast<int>((2.5 - p.y()) * ppm);
    return img.pixels[static_cast<std::size_t>(row) * img.width + col];
  };
  int dark = 0;
  for (std::size_t i = 0; i < w.polyline.size(); i += 8) dark += at(w.polyline[i]) < 120;
  EXPECT_GT(dark, static_cast<int>(w.polyline.size() / 8) * 9 / 10);
  EXPECT_EQ(at(Vec2(2.45, 2.45)), 200);  // a corner: clear floor
  WorldConfig spotted;
  spotted.spot_count = 1;
  const World s = generate_world(3, spotted);
  const GrayImage simg = render_floor(s, ppm);
  const Spot& spot = s.spots[0];
  const int col = static_cast<int>((spot.centre.x() + 2.5) * ppm),
            row = static_cast<int>((2.5 - spot.centre.y()) * ppm);
  EXPECT_NEAR(simg.pixels[static_cast<std::size_t>(row) * simg.width + col], spot.gray, 1);
}

}  // namespace
}  // namespace korevo::desktop
