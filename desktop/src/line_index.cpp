#include "korevo/desktop/line_index.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace korevo::desktop {
namespace {

// Squared distance from p to the piece ab: the piece's parameter at p is
// clamp((p - a).(b - a) / |b - a|^2, 0, 1), without the division where the
// clamp decides (along <= 0 gives 0 and along >= len2 gives 1: a correctly
// rounded quotient is at least 1 exactly when along >= len2; a zero of
// either sign moves no coordinate). The run's fitness asks this at every
// physics step, and most pieces it looks at project off their ends.
double piece_distance2(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm(), along = (p - a).dot(ab);
  const double t = !(len2 > 0) || along <= 0 ? 0.0 : along >= len2 ? 1.0 : along / len2;
  return (a + t * ab - p).squaredNorm();
}

}  // namespace

LineIndex::LineIndex(const World& w, double reach_m, double cell_m)
    : polyline_(w.polyline),
      segments_(w.config.segments),
      per_segment_(static_cast<int>((w.polyline.size() - 1) / w.config.segments)),
      reach_(reach_m),
      cell_(cell_m),
      half_(w.config.floor_size_m / 2) {
  if (segments_ < 1 || segments_ >= kNoSegment || per_segment_ < 1)
    throw std::invalid_argument("a line of " + std::to_string(segments_) + " segments cannot be indexed");
  // A query looks `window_` segments either side of its cell's: enough for
  // the nearest point to move along the line by the query's distance from
  // the cell's centre (half a diagonal), and one more: 2 for segments at
  // least that long, as the paper's 200 on lines of metres are.
  double length = 0;
  for (std::size_t i = 0; i + 1 < polyline_.size(); ++i) length += (polyline_[i + 1] - polyline_[i]).norm();
  const double segment_m = length / segments_;
  window_ =
      segment_m > 0 ? std::max(2, static_cast<int>(std::ceil(cell_ / std::sqrt(2.0) / segment_m)) + 1) : segments_;
  cells_ = static_cast<int>(std::ceil(2 * half_ / cell_));
  cell_segment_.assign(static_cast<std::size_t>(cells_) * cells_, kNoSegment);
  std::vector<float> best(cell_segment_.size(), 1e9f);
  // A cell's centre within reach + a cell's diagonal of a piece: any query
  // point in the cell within reach of the line is then covered.
  const double margin = reach_ + cell_;
  for (std::size_t i = 0; i + 1 < polyline_.size(); ++i) {
    const Vec2 a = polyline_[i], b = polyline_[i + 1];
    const int segment = static_cast<int>(i) / per_segment_;
    const int c0 = std::max(0, static_cast<int>((std::min(a.x(), b.x()) - margin + half_) / cell_));
    const int c1 = std::min(cells_ - 1, static_cast<int>((std::max(a.x(), b.x()) + margin + half_) / cell_));
    const int r0 = std::max(0, static_cast<int>((std::min(a.y(), b.y()) - margin + half_) / cell_));
    const int r1 = std::min(cells_ - 1, static_cast<int>((std::max(a.y(), b.y()) + margin + half_) / cell_));
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) {
        const Vec2 centre(-half_ + (c + 0.5) * cell_, -half_ + (r + 0.5) * cell_);
        const double d2 = piece_distance2(centre, a, b);
        const std::size_t k = static_cast<std::size_t>(r) * cells_ + c;
        if (d2 <= margin * margin && d2 < best[k]) {
          best[k] = static_cast<float>(d2);
          cell_segment_[k] = static_cast<std::uint16_t>(segment);
        }
      }
  }
}

LineDistance LineIndex::nearest_in(double x, double y, int first, int last) const {
  const Vec2 p(x, y);
  LineDistance out;
  double best = 1e300;
  int best_piece = -1;
  const int i0 = std::max(first, 0) * per_segment_;
  const int i1 = std::min(last + 1, segments_) * per_segment_;
  for (int i = i0; i < i1; ++i) {
    const double d2 = piece_distance2(p, polyline_[i], polyline_[i + 1]);
    if (d2 < best) {
      best = d2;
      best_piece = i;
    }
  }
  if (best_piece >= 0) {
    out.segment = best_piece / per_segment_;
    const Vec2 dir = (polyline_[best_piece + 1] - polyline_[best_piece]).normalized();
    out.tangent_x = dir.x();
    out.tangent_y = dir.y();
  }
  out.distance = std::sqrt(best);
  return out;
}

LineDistance LineIndex::nearest(double x, double y) const {
  const int c = static_cast<int>(std::floor((x + half_) / cell_)),
            r = static_cast<int>(std::floor((y + half_) / cell_));
  if (c < 0 || r < 0 || c >= cells_ || r >= cells_) return {};
  const int s = cell_segment_[static_cast<std::size_t>(r) * cells_ + c];
  if (s == kNoSegment) return {};
  LineDistance d = nearest_in(x, y, s - window_, s + window_);
  if (d.distance > reach_) return {};
  return d;
}

LineDistance LineIndex::nearest_exhaustive(double x, double y) const { return nearest_in(x, y, 0, segments_ - 1); }

}  // namespace korevo::desktop
