#pragma once
// The joint path of the deformation (Sec. 3.6): a cubic spline through k nodes (t_i, q_i) on
// arbitrary knots, every coordinate alike. Two equivalent forms:
// - local: on knot interval i the spline depends on the node values y_i, y_{i+1} and the knot
//   second derivatives M_i, M_{i+1} only, and M solves the banded spline equations A M = R y
//   (+ r shift): evaluating, differentiating (by the adjoint A^T) and optimising with M as further
//   variables (sparse_deformation.hpp) cost O(k);
// - basis weights: q(t) = sum_i b_i(t) q_i and dq/dt = sum_i b'_i(t) q_i (dense, O(k) per time).
// End conditions: not-a-knot (default), natural, or periodic, where q_k = q_1 + shift (revolute
// angles may end whole turns apart) and the end slopes agree (docs/errata.md §12).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <vector>

namespace bb::deform {

enum class SplineEnds { kNotAKnot, kNatural, kPeriodic };

/// The spline on one knot interval: q(t) = cy0 y_a + cy1 y_b + cm0 M_a + cm1 M_b (+ cy1 shift
/// across the periodic seam), dq/dt likewise with the d* weights.
struct LocalWeights {
  int interval = 0;
  int a = 0, b = 0;  ///< independent node (and knot row of M) at the interval's left and right knot
  bool seam = false; ///< periodic: the right knot is the first node shifted (y_b + shift)
  double cy0 = 0, cy1 = 0, cm0 = 0, cm1 = 0;
  double dy0 = 0, dy1 = 0, dm0 = 0, dm1 = 0;
};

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

  /// The local form at t (O(log k)).
  [[nodiscard]] LocalWeights local(double t) const;
  /// The knot second derivatives of the spline through Y (one row per independent node, one column
  /// per coordinate): the banded solve of A M = R Y + r shift^T (O(k)).
  [[nodiscard]] Eigen::MatrixXd second_derivatives(const Eigen::MatrixXd& Y, const Eigen::VectorXd& shift) const;
  /// The value (and slope) at t from Y and its M = second_derivatives(Y, shift).
  void evaluate(const Eigen::MatrixXd& Y, const Eigen::MatrixXd& M, const Eigen::VectorXd& shift, double t,
                Eigen::Ref<Eigen::VectorXd> q, Eigen::VectorXd* qd = nullptr) const;
  /// The chain rule through M = A^-1 (R Y + r shift^T): adds R^T A^-T dG_dM to dG_dY (the adjoint
  /// of the banded solve, O(k)).
  void add_through_second_derivatives(const Eigen::MatrixXd& dG_dM, Eigen::MatrixXd& dG_dY) const;
  /// The spline equations A M = R y + r shift (one row per independent node).
  [[nodiscard]] const Eigen::SparseMatrix<double, Eigen::RowMajor>& knot_matrix() const { return A_; }
  [[nodiscard]] const Eigen::SparseMatrix<double, Eigen::RowMajor>& node_matrix() const { return R_; }
  [[nodiscard]] const Eigen::VectorXd& shift_vector() const { return r_; }

 private:
  struct Factors;
  std::vector<double> t_;
  SplineEnds ends_;
  Eigen::SparseMatrix<double, Eigen::RowMajor> A_, R_;
  Eigen::VectorXd r_;
  std::shared_ptr<const Factors> lu_;  // the sparse LU of A and of A^T (shared by copies)
  Eigen::MatrixXd S_;        // second derivatives at the knots: M = S y (y: independent values), for basis()
  Eigen::VectorXd S_shift_;  // and the shift's part of M (periodic)
};

}  // namespace bb::deform
