#pragma once
// Hand-made worlds for the desktop tests.
#include "korevo/desktop/world.hpp"

namespace korevo::desktop::test {

// No spots and a straight east-west line along y = 0 from x = -2 to x = 2:
// 200 segments of 2 cm, segment k spanning x in [-2 + 0.02 k, -2 + 0.02 (k + 1)].
inline World straight_line_world() {
  WorldConfig cfg;
  cfg.spot_count = 0;
  World w = generate_world(1, cfg);
  NurbsCurve line({Vec2(-2, 0), Vec2(2, 0)}, {1.0, 1.0}, {0, 0, 1, 1}, 1);
  std::vector<double> segment_u;
  std::vector<Vec2> poly;
  for (int k = 0; k <= cfg.segments; ++k) segment_u.push_back(static_cast<double>(k) / cfg.segments);
  for (int i = 0; i <= 8 * cfg.segments; ++i) poly.push_back(line.point(i / (8.0 * cfg.segments)));
  return World{line, segment_u, poly, {}, cfg, 1};
}

}  // namespace korevo::desktop::test
