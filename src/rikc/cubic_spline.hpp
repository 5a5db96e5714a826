#pragma once
// Interpolating cubic spline through values at uniform knots t_i = i / (N - 1) on [0, 1], vector
// valued. Not-a-knot end conditions by default (MATLAB's `spline`: a line for N = 2, the parabola
// for N = 3), natural (zero second derivative) or periodic (a closed curve: the last waypoint equals
// the first, and the first and second derivatives agree at t = 0 and t = 1) as options.
#include <Eigen/Core>

namespace bb::rikc {

enum class SplineEnd { kNotAKnot, kNatural, kPeriodic };

class CubicSpline {
 public:
  /// values: N x d, one row per knot, N >= 2 (N >= 3 periodic). Throws bb::InvalidInput for too few
  /// rows, non-finite values, or periodic end conditions whose last row differs from the first.
  explicit CubicSpline(Eigen::MatrixXd values, SplineEnd end = SplineEnd::kNotAKnot);

  [[nodiscard]] int dim() const { return static_cast<int>(values_.cols()); }
  [[nodiscard]] int knots() const { return static_cast<int>(values_.rows()); }
  /// Value and derivative at t (clamped to the end polynomials outside [0, 1]); each pointer may be
  /// null and otherwise has room for dim() entries.
  void evaluate(double t, double* value, double* derivative) const;

 private:
  void periodic();

  Eigen::MatrixXd values_;  // N x d
  Eigen::MatrixXd second_;  // N x d second derivatives at the knots
  double h_ = 1.0;
};

}  // namespace bb::rikc
