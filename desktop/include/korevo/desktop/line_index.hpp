#pragma once
// The per-line precomputation that makes the fitness test cheap at every
// physics step: a raster over the floor (2 cm cells) holding, for each cell
// near the line, the segment nearest its centre. A query looks that segment
// and its neighbours up exactly on the densely sampled line, so the answer is
// exact to the sampling, not to the raster.
#include <cstdint>
#include <vector>

#include "korevo/desktop/world.hpp"

namespace korevo::desktop {

struct LineDistance {
  int segment = -1;                     // segment holding the nearest point of the line; -1: farther than reach
  double distance = 1e9;                // metres from the query point to the line
  double tangent_x = 0, tangent_y = 0;  // unit tangent of the line there (towards the line's end)
};

class LineIndex {
 public:
  // Answers exactly within `reach_m` of the line; beyond it, segment -1.
  explicit LineIndex(const World& world, double reach_m = 0.15, double cell_m = 0.02);

  LineDistance nearest(double x, double y) const;
  // Exhaustive search over the whole line (for tests and the oracle's start).
  LineDistance nearest_exhaustive(double x, double y) const;

  int segments() const { return segments_; }
  double reach() const { return reach_; }
  const std::vector<Vec2>& polyline() const { return polyline_; }
  int points_per_segment() const { return per_segment_; }

 private:
  LineDistance nearest_in(double x, double y, int first_segment, int last_segment) const;

  std::vector<Vec2> polyline_;
  int segments_, per_segment_;
  double reach_, cell_, half_;
  int cells_, window_;
  // kNoSegment: no segment within reach of the cell. 16 bits hold every
  // segment count a world file allows (line.segments, at most 10000).
  static constexpr std::uint16_t kNoSegment = 0xffff;
  std::vector<std::uint16_t> cell_segment_;
};

}  // namespace korevo::desktop
