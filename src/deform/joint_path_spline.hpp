#pragma once
// The joint path of the deformation (Sec. 3.6): a cubic spline through k nodes (t_i, q_i) on
// arbitrary knots, every coordinate alike. The spline is linear in the node values, so it is kept
// as basis weights: q(t) = sum_i b_i(t) q_i and dq/dt = sum_i b'_i(t) q_i, which make the gradient
// of the path cost with respect to the nodes exact. End conditions: not-a-knot (default), natural,
// or periodic, where q_k = q_1 + shift (revolute angles may end whole turns apart) and the end
// slopes agree (docs/errata.md §12).
#include <Eigen/Core>
#include <vector>

namespace bb::deform {

enum class SplineEnds { kNotAKnot, kNatural, kPeriodic };

class JointPathSpline {
 public:
  /// times strictly increasing, at least 2 (3 for periodic). Throws bb::InvalidInput otherwise.
  JointPathSpline(std::vector<double> times, SplineEnds ends = SplineEnds::kNotAKnot);

  [[nodiscard]] int nodes() const { return static_cast<int>(t_.size()); }
  /// The node values the spline depends on: k, or k - 1 when periodic (q_k = q_1 + shift).
  [[nodiscard]] int independent_nodes() const { return ends_ == SplineEnds::kPeriodic ? nodes() - 1 : nodes(); }
  [[nodiscard]] const std::vector<double>& times() const { return t_; }
  [[nodiscard]] SplineEnds ends() const { return ends_; }

  /// Weights over the independent nodes at t, and for a periodic spline the weights c, dc of the
  /// shift: q(t) = sum_i b_i q_i + c shift, dq/dt = sum_i db_i q_i + dc shift.
  void basis(double t, Eigen::VectorXd& b, Eigen::VectorXd& db, double* c = nullptr, double* dc = nullptr) const;

 private:
  std::vector<double> t_;
  SplineEnds ends_;
  Eigen::MatrixXd S_;      // second derivatives at the knots: M = S y (y: independent values)
  Eigen::VectorXd S_shift_;  // and the shift's part of M (periodic)
};

}  // namespace bb::deform
