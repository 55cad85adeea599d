#pragma once
// The line-following world of the seed paper (section 3): a 5 m x 5 m clear
// gray floor with darker gray spots, a black NURBS line around the centre
// divided into segments of equal arc length, and a uniform background
// outside. Generated from a seed; the generator is written down in
// docs/simulation.md.
#include <cstdint>
#include <vector>

#include "korevo/core/gray_file.hpp"
#include "korevo/desktop/nurbs.hpp"

namespace korevo::desktop {

// Every parameter with its default and meaning (docs/simulation.md).
struct WorldConfig {
  double floor_size_m = 5.0;      // the floor is a square centred on the origin
  int floor_gray = 200;           // clear gray floor
  int spot_count = 60;            // darker gray spots, uniformly placed on the floor
  double spot_radius_min_m = 0.05, spot_radius_max_m = 0.25;
  int spot_gray_min = 150, spot_gray_max = 185;
  double line_width_m = 0.02;     // black tape
  int line_gray = 20;
  int line_control_points = 7;    // cubic NURBS
  double line_radius_min_m = 0.8, line_radius_max_m = 1.8;  // control points' distance from the centre
  double line_sweep_min_deg = 240, line_sweep_max_deg = 330;  // angle the control points span around the centre
  double line_weight_min = 0.5, line_weight_max = 2.0;
  int segments = 200;             // the paper's 200 fragments of equal length
  int background_gray_medium = 128;  // outside the floor, first generations
  int background_gray_black = 0;     // outside the floor, later (the real scene)
};

struct Spot {
  Vec2 centre;
  double radius;
  int gray;
};

struct World {
  NurbsCurve line;
  std::vector<double> segment_u;    // segments + 1 parameters: segment k spans [u_k, u_k+1]
  std::vector<Vec2> polyline;       // the line sampled densely (8 points a segment), for rasterising
  std::vector<Spot> spots;
  WorldConfig config;
  std::uint64_t seed = 0;
};

World generate_world(std::uint64_t seed, const WorldConfig& config = {});

// The floor as seen from above (spots and an antialiased line), `pixels_per_m`
// resolution, row 0 at y = +size/2 (north up), column 0 at x = -size/2: the
// image to project onto the lab floor.
GrayImage render_floor(const World& world, double pixels_per_m);

}  // namespace korevo::desktop
