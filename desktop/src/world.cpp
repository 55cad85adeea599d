#include "korevo/desktop/world.hpp"

#include <algorithm>
#include <cmath>

#include "korevo/core/random.hpp"
#include "korevo/desktop/simulation.hpp"

namespace korevo::desktop {

double gaussian(Rng& rng) {
  const double u1 = 1.0 - rng.unit();  // (0, 1]
  const double u2 = rng.unit();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * M_PI * u2);
}
namespace {

double uniform(Rng& rng, double lo, double hi) { return lo + (hi - lo) * rng.unit(); }

// The search scenario: a line on a ring around the centre.
NurbsCurve ring_line(Rng& rng, const WorldConfig& c) {
  // Control points on a noisy arc around the centre: a start angle, a sweep,
  // and for each point a radius, all uniform in their ranges.
  const double start = uniform(rng, 0.0, 2 * M_PI);
  const double sweep = uniform(rng, c.line_sweep_min_deg, c.line_sweep_max_deg) * M_PI / 180;
  const double direction = rng.chance(0.5) ? 1.0 : -1.0;
  std::vector<Vec2> control;
  std::vector<double> weights;
  for (int i = 0; i < c.line_ring_control_points; ++i) {
    const double a = start + direction * sweep * i / (c.line_ring_control_points - 1);
    const double r = uniform(rng, c.line_radius_min_m, c.line_radius_max_m);
    control.emplace_back(r * std::cos(a), r * std::sin(a));
    weights.push_back(uniform(rng, c.line_weight_min, c.line_weight_max));
  }
  return NurbsCurve::clamped_uniform(std::move(control), std::move(weights), 3);
}

// One walk of `points` control points from p, first along `heading`,
// appended to control and weights (p's own only when they are empty).
void walk(Rng& rng, const WorldConfig& c, Vec2 p, double heading, int points, std::vector<Vec2>& control,
          std::vector<double>& weights) {
  const double turn_max = c.line_turn_max_deg * M_PI / 180;
  if (control.empty()) {
    control.push_back(p);
    weights.push_back(uniform(rng, c.line_weight_min, c.line_weight_max));
  }
  for (int i = 1; i < points; ++i) {
    const double step = uniform(rng, c.line_step_min_m, c.line_step_max_m);
    if (i > 1) heading += uniform(rng, -turn_max, turn_max);
    Vec2 next = p + step * Vec2(std::cos(heading), std::sin(heading));
    const double to_centre = std::atan2(-p.y(), -p.x());
    if (next.norm() > c.line_region_m) {
      // Turn towards the centre by as much as the walk may turn.
      heading += std::clamp(std::remainder(to_centre - heading, 2 * M_PI), -turn_max, turn_max);
      next = p + step * Vec2(std::cos(heading), std::sin(heading));
    }
    if (next.cwiseAbs().maxCoeff() > c.floor_size_m / 2 - 0.15) {
      // Never off the floor: straight for the centre, at most as far as it.
      heading = to_centre;
      next = p + std::min(step, p.norm()) * Vec2(std::cos(heading), std::sin(heading));
    }
    p = next;
    control.push_back(p);
    weights.push_back(uniform(rng, c.line_weight_min, c.line_weight_max));
  }
}

// The paper scenario: the line begins at the robot's start and walks
// through the centre region. Its first direction is the robot's heading, give
// or take start_heading_sd_deg; each later control point turns the walk by
// up to turn_max_deg, and beyond region_m from the centre the walk turns back
// towards it, so that the line stays "around the center region" (section 3).
NurbsCurve walk_line(Rng& rng, const WorldConfig& c, const Pose& start) {
  const double offset_angle = uniform(rng, 0.0, 2 * M_PI), offset = uniform(rng, 0.0, c.line_start_offset_m);
  const Vec2 p(start.x + offset * std::cos(offset_angle), start.y + offset * std::sin(offset_angle));
  double heading = start.heading + c.line_start_heading_sd_deg * M_PI / 180 * gaussian(rng);
  std::vector<Vec2> control;
  std::vector<double> weights;
  if (c.line_walk_back_control_points == 0) {
    walk(rng, c, p, heading, c.line_walk_control_points, control, weights);
    return NurbsCurve::clamped_uniform(std::move(control), std::move(weights), 3);
  }
  // Through the start: the back walk, reversed, then the first walk; the
  // robot faces the back walk on even odds.
  if (rng.chance(0.5)) heading += M_PI;
  walk(rng, c, p, heading + M_PI, c.line_walk_back_control_points, control, weights);
  std::reverse(control.begin(), control.end());
  std::reverse(weights.begin(), weights.end());
  walk(rng, c, p, heading, c.line_walk_control_points, control, weights);
  return NurbsCurve::clamped_uniform(std::move(control), std::move(weights), 3);
}

}  // namespace

World generate_world(std::uint64_t seed, const WorldConfig& c, const Pose& start) {
  Rng rng(seed);
  World w{c.scenario == ScenarioKind::Paper ? walk_line(rng, c, start) : ring_line(rng, c), {}, {}, {}, c, seed};
  const double length = w.line.length();
  for (int k = 0; k <= c.segments; ++k) w.segment_u.push_back(w.line.parameter_at(length * k / c.segments));
  for (int k = 0; k < c.segments; ++k)
    for (int j = 0; j < 8; ++j) {
      const double u = w.segment_u[k] + (w.segment_u[k + 1] - w.segment_u[k]) * j / 8;
      w.polyline.push_back(w.line.point(u));
    }
  w.polyline.push_back(w.line.point(w.line.u_max()));
  const double half = c.floor_size_m / 2;
  for (int i = 0; i < c.spot_count; ++i) {
    Spot s;
    s.centre = Vec2(uniform(rng, -half, half), uniform(rng, -half, half));
    s.radius = uniform(rng, c.spot_radius_min_m, c.spot_radius_max_m);
    s.gray = static_cast<int>(rng.between(c.spot_gray_min, c.spot_gray_max));
    w.spots.push_back(s);
  }
  return w;
}

GrayImage render_floor(const World& w, double ppm) {
  const WorldConfig& c = w.config;
  const int n = std::max(1, static_cast<int>(std::lround(c.floor_size_m * ppm)));
  const double half = c.floor_size_m / 2, px = c.floor_size_m / n;
  GrayImage img{n, n, std::vector<std::uint8_t>(static_cast<std::size_t>(n) * n)};
  auto centre_of = [&](int col, int row) { return Vec2(-half + (col + 0.5) * px, half - (row + 0.5) * px); };
  // Each spot's and line piece's pixel box (columns c0..c1, rows r0..r1).
  struct Box {
    int c0, c1, r0, r1;
  };
  std::vector<Box> spot_boxes, piece_boxes;
  for (const Spot& s : w.spots)
    spot_boxes.push_back({std::max(0, static_cast<int>((s.centre.x() - s.radius + half) / px)),
                          std::min(n - 1, static_cast<int>((s.centre.x() + s.radius + half) / px)),
                          std::max(0, static_cast<int>((half - s.centre.y() - s.radius) / px)),
                          std::min(n - 1, static_cast<int>((half - s.centre.y() + s.radius) / px))});
  // The line: the distance from each nearby pixel centre to the polyline.
  const double reach = c.line_width_m / 2 + 2 * px;
  for (std::size_t i = 0; i + 1 < w.polyline.size(); ++i) {
    const Vec2 a = w.polyline[i], b = w.polyline[i + 1];
    piece_boxes.push_back({std::max(0, static_cast<int>((std::min(a.x(), b.x()) - reach + half) / px)),
                           std::min(n - 1, static_cast<int>((std::max(a.x(), b.x()) + reach + half) / px)),
                           std::max(0, static_cast<int>((half - std::max(a.y(), b.y()) - reach) / px)),
                           std::min(n - 1, static_cast<int>((half - std::min(a.y(), b.y()) + reach) / px))});
  }
  // A band of rows at a time: the per-pixel gray and distance of a large
  // floor (a 20 m one holds 16 million pixels) never held at once. Every
  // pixel gets the same arithmetic as over the whole floor (min is
  // exact in any order), so the image does not depend on the band height.
  constexpr int kBand = 64;
  const std::size_t band_pixels = static_cast<std::size_t>(std::min(n, kBand)) * n;
  std::vector<double> gray(band_pixels), dist(band_pixels);
  for (int top = 0; top < n; top += kBand) {
    const int bottom = std::min(n, top + kBand) - 1;
    std::fill(gray.begin(), gray.end(), static_cast<double>(c.floor_gray));
    std::fill(dist.begin(), dist.end(), 1e9);
    for (std::size_t k = 0; k < w.spots.size(); ++k) {  // spots overlap: the darker wins
      const Spot& s = w.spots[k];
      const Box& box = spot_boxes[k];
      for (int row = std::max(box.r0, top); row <= std::min(box.r1, bottom); ++row)
        for (int col = box.c0; col <= box.c1; ++col) {
          const double d = (centre_of(col, row) - s.centre).norm();
          const double cover = std::clamp(0.5 + (s.radius - d) / px, 0.0, 1.0);
          double& g = gray[static_cast<std::size_t>(row - top) * n + col];
          g = std::min(g, c.floor_gray + cover * (s.gray - c.floor_gray));
        }
    }
    for (std::size_t i = 0; i < piece_boxes.size(); ++i) {
      const Box& box = piece_boxes[i];
      if (box.r1 < top || box.r0 > bottom) continue;
      const Vec2 a = w.polyline[i], b = w.polyline[i + 1];
      const Vec2 ab = b - a;
      const double len2 = std::max(ab.squaredNorm(), 1e-18);
      for (int row = std::max(box.r0, top); row <= std::min(box.r1, bottom); ++row)
        for (int col = box.c0; col <= box.c1; ++col) {
          const Vec2 p = centre_of(col, row);
          const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
          double& d = dist[static_cast<std::size_t>(row - top) * n + col];
          d = std::min(d, (p - (a + t * ab)).norm());
        }
    }
    const std::size_t rows = static_cast<std::size_t>(bottom - top + 1) * n;
    std::uint8_t* out = img.pixels.data() + static_cast<std::size_t>(top) * n;
    for (std::size_t i = 0; i < rows; ++i) {
      const double cover = std::clamp(0.5 + (c.line_width_m / 2 - dist[i]) / px, 0.0, 1.0);
      const double g = gray[i] + cover * (c.line_gray - gray[i]);
      out[i] = static_cast<std::uint8_t>(std::clamp(std::lround(g), 0L, 255L));
    }
  }
  return img;
}

}  // namespace korevo::desktop
