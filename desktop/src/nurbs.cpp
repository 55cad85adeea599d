#include "korevo/desktop/nurbs.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace korevo::desktop {
namespace {

// 5-point Gauss-Legendre nodes and weights on [-1, 1].
constexpr double kGaussX[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
constexpr double kGaussW[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                               0.2369268850561891};
constexpr int kPiecesPerSpan = 32;

}  // namespace

NurbsCurve::NurbsCurve(std::vector<Vec2> control, std::vector<double> weights, std::vector<double> knots, int degree)
    : control_(std::move(control)), weights_(std::move(weights)), knots_(std::move(knots)), degree_(degree) {
  const std::size_t n = control_.size();
  if (degree_ < 1 || n < static_cast<std::size_t>(degree_ + 1) || weights_.size() != n ||
      knots_.size() != n + degree_ + 1)
    throw std::invalid_argument("NURBS: inconsistent control points, weights, knots and degree");
  for (double w : weights_)
    if (!(w > 0)) throw std::invalid_argument("NURBS: weights must be positive");
  if (!std::is_sorted(knots_.begin(), knots_.end())) throw std::invalid_argument("NURBS: knots must not decrease");
  // Cumulative arc length over every knot span, in equal parameter pieces.
  table_u_.push_back(u_min());
  table_s_.push_back(0.0);
  for (std::size_t k = degree_; k + degree_ + 1 < knots_.size(); ++k) {
    const double a = knots_[k], b = knots_[k + 1];
    if (b <= a) continue;
    for (int i = 1; i <= kPiecesPerSpan; ++i) {
      const double u0 = a + (b - a) * (i - 1) / kPiecesPerSpan, u1 = a + (b - a) * i / kPiecesPerSpan;
      table_u_.push_back(u1);
      table_s_.push_back(table_s_.back() + integrate(u0, u1));
    }
  }
}

NurbsCurve NurbsCurve::clamped_uniform(std::vector<Vec2> control, std::vector<double> weights, int degree) {
  const int n = static_cast<int>(control.size());
  std::vector<double> knots;
  for (int i = 0; i <= degree; ++i) knots.push_back(0.0);
  const int interior = n - degree - 1;
  for (int i = 1; i <= interior; ++i) knots.push_back(static_cast<double>(i) / (interior + 1));
  for (int i = 0; i <= degree; ++i) knots.push_back(1.0);
  return NurbsCurve(std::move(control), std::move(weights), std::move(knots), degree);
}

int NurbsCurve::span(double u) const {
  const int n = static_cast<int>(control_.size()) - 1;
  if (u >= knots_[n + 1]) return n;  // the end belongs to the last span
  if (u <= knots_[degree_]) return degree_;
  // Binary search for knots[k] <= u < knots[k + 1].
  const auto it = std::upper_bound(knots_.begin() + degree_, knots_.begin() + n + 1, u);
  return static_cast<int>(it - knots_.begin()) - 1;
}

void NurbsCurve::homogeneous(double u, Eigen::Vector3d& a, Eigen::Vector3d& da) const {
  const int p = degree_, k = span(u);
  // Basis functions and first derivatives (Piegl and Tiller A2.3, n = 1).
  std::vector<double> left(p + 1), right(p + 1);
  std::vector<std::vector<double>> ndu(p + 1, std::vector<double>(p + 1));
  ndu[0][0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - knots_[k + 1 - j];
    right[j] = knots_[k + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  a.setZero();
  da.setZero();
  for (int r = 0; r <= p; ++r) {
    const double n0 = ndu[r][p];
    // First derivative: p * (N_{r-1,p-1} / (u_{k+r} - u_{k+r-p}) - N_{r,p-1} / (u_{k+r+1} - u_{k+r+1-p})).
    double d = 0.0;
    if (r >= 1) d += ndu[r - 1][p - 1] / ndu[p][r - 1];
    if (r <= p - 1) d -= ndu[r][p - 1] / ndu[p][r];
    d *= p;
    const int i = k - p + r;
    const Eigen::Vector3d pw(weights_[i] * control_[i].x(), weights_[i] * control_[i].y(), weights_[i]);
    a += n0 * pw;
    da += d * pw;
  }
}

Vec2 NurbsCurve::point(double u) const {
  Eigen::Vector3d a, da;
  homogeneous(std::clamp(u, u_min(), u_max()), a, da);
  return a.head<2>() / a.z();
}

Vec2 NurbsCurve::derivative(double u) const {
  Eigen::Vector3d a, da;
  homogeneous(std::clamp(u, u_min(), u_max()), a, da);
  const Vec2 c = a.head<2>() / a.z();
  return (da.head<2>() - da.z() * c) / a.z();  // (A' - w' C) / w
}

double NurbsCurve::integrate(double a, double b) const {
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  double s = 0.0;
  for (int i = 0; i < 5; ++i) s += kGaussW[i] * speed(mid + half * kGaussX[i]);
  return s * half;
}

double NurbsCurve::length_to(double u) const {
  u = std::clamp(u, u_min(), u_max());
  const auto it = std::upper_bound(table_u_.begin(), table_u_.end(), u);
  const std::size_t i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, it - table_u_.begin() - 1));
  return table_s_[i] + integrate(table_u_[i], u);
}

double NurbsCurve::parameter_at(double s) const {
  s = std::clamp(s, 0.0, length());
  const auto it = std::upper_bound(table_s_.begin(), table_s_.end(), s);
  const std::size_t i =
      std::min(table_s_.size() - 2, static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, it - table_s_.begin() - 1)));
  // Safeguarded Newton inside the bracket [table_u_[i], table_u_[i + 1]].
  double lo = table_u_[i], hi = table_u_[i + 1];
  double u = lo + (hi - lo) * (s - table_s_[i]) / std::max(1e-300, table_s_[i + 1] - table_s_[i]);
  for (int iter = 0; iter < 30; ++iter) {
    const double f = table_s_[i] + integrate(table_u_[i], u) - s;
    if (std::abs(f) < 1e-12) break;
    if (f > 0)
      hi = u;
    else
      lo = u;
    const double v = speed(u);
    double next = v > 0 ? u - f / v : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // Newton left the bracket: bisect
    u = next;
  }
  return u;
}

}  // namespace korevo::desktop
