#pragma once
// Planar NURBS curves: evaluation by the B-spline basis (Piegl and Tiller's
// algorithms A2.1 and A2.3), arc length by Gauss-Legendre quadrature, and the
// parameters that split a curve into pieces of equal length.
#include <Eigen/Core>
#include <vector>

namespace korevo::desktop {

using Vec2 = Eigen::Vector2d;

class NurbsCurve {
 public:
  // `control` points with `weights` (> 0), degree p, and a clamped knot vector
  // of control.size() + p + 1 non-decreasing knots.
  NurbsCurve(std::vector<Vec2> control, std::vector<double> weights, std::vector<double> knots, int degree);
  // A clamped curve with uniform interior knots over [0, 1].
  static NurbsCurve clamped_uniform(std::vector<Vec2> control, std::vector<double> weights, int degree);

  double u_min() const { return knots_[degree_]; }
  double u_max() const { return knots_[knots_.size() - degree_ - 1]; }
  Vec2 point(double u) const;
  Vec2 derivative(double u) const;  // dC/du

  // Length of the curve between u_min() and u.
  double length_to(double u) const;
  double length() const { return table_s_.back(); }
  // The parameter at arc length s (0 <= s <= length()).
  double parameter_at(double s) const;

 private:
  int span(double u) const;
  // Homogeneous point (w x, w y, w) and its derivative at u.
  void homogeneous(double u, Eigen::Vector3d& a, Eigen::Vector3d& da) const;
  double speed(double u) const { return derivative(u).norm(); }
  double integrate(double a, double b) const;

  std::vector<Vec2> control_;
  std::vector<double> weights_, knots_;
  int degree_;
  std::vector<double> table_u_, table_s_;  // cumulative arc length at fine parameter steps
};

}  // namespace korevo::desktop
