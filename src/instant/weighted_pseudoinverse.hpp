#pragma once
// The weighted pseudoinverse (2.6) through a factor of W: for W = L L^T and A = J L^-T, the
// minimiser of 1/2 v^T W v subject to J v = b is v = L^-T A^# b. A^T (n x m, m <= n) is factored
// A^T = Q R by Gram-Schmidt with one reorthogonalisation (orthogonal to rounding, "twice is
// enough"), and a well-conditioned A gives A^# b = Q R^-T b, accurate to the rounding times
// cond(A) like any orthogonal factorisation. Rank deficiency is detected, not inverted: where R's
// condition number comes within a factor 10 m of 1 / rank_tolerance, the rank-revealing complete
// orthogonal decomposition of A decides, as it did for every A before session 21, and where that
// finds A rank deficient the solve switches to an SVD of A (the minimum-norm least-squares
// solution, and the singular values for the report). The null-space projection (2.8) is the same
// problem about a preferred velocity.
#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "rikc/types.hpp"

namespace bb::instant {

struct PseudoinverseInfo {
  int rank = 0;                     ///< numerical rank of J W^-1/2
  /// the smallest |R_jj| of its QR (Gram-Schmidt; of the pivoted QR when that decided the rank; the
  /// m-th singular value when rank deficient)
  double smallest_pivot = 0.0;
  double largest_pivot = 0.0;       ///< the largest |R_jj| (the largest singular value when rank deficient)
  bool positive_definite_weight = true;
};

/// A reusable workspace: factor once per (J, W), then solve for any number of right-hand sides.
/// Allocation free for the bounded sizes of rikc/types.hpp.
class WeightedPseudoinverse {
 public:
  /// Factors W = L L^T and the QR of (J L^-T)^T (or its complete orthogonal decomposition), keeping a copy of J
  /// (bounded size: no allocation). rank_tolerance is relative to the largest pivot. Returns the
  /// rank information. The solves below use the last factor; before the first one they throw.
  PseudoinverseInfo factor(const TaskJacobian& J, const JointMatrix& W, double rank_tolerance = 1e-10);
  /// v = J^#W b (2.6), the minimum-W-norm solution of J v = b (least-squares if b is out of range).
  void solve(const TaskVector& b, JointVector& v) const;
  /// v = J^#W b + (I - J^#W J) v_preferred (2.8): the admissible velocity W-closest to v_preferred.
  void solve_about(const TaskVector& b, const JointVector& v_preferred, JointVector& v) const;
  /// x <- W^-1 x with the factor of the last factor() call.
  void weight_solve_in_place(JointVector& x) const { llt_.solveInPlace(x); }
  [[nodiscard]] const PseudoinverseInfo& info() const { return info_; }

 private:
  Eigen::LLT<JointMatrix> llt_;
  BoundedMatrix<kMaxJointCoordinates, kMaxTaskCoordinates> at_;  // (J L^-T)^T = L^-1 J^T
  TaskJacobian a_;                                                // J L^-T
  BoundedMatrix<kMaxJointCoordinates, kMaxTaskCoordinates> q_;  // Q of A^T = Q R (n x m)
  BoundedMatrix<kMaxTaskCoordinates, kMaxTaskCoordinates> r_;    // R (m x m, upper)
  bool orthogonal_ = false;  // A well conditioned by its QR: the solves use Q and R
  double inverse_[kMaxTaskCoordinates] = {};  // a column of R^-1 (the condition estimate)
  Eigen::CompleteOrthogonalDecomposition<TaskJacobian> cod_;
  Eigen::JacobiSVD<TaskJacobian> svd_;  // the rank-deficient path
  bool rank_deficient_ = false;
  bool factor_orthogonal(double rank_tolerance);
  TaskJacobian J_;       // the J of the last factor(), for solve_about
  bool factored_ = false;
  PseudoinverseInfo info_;
};

}  // namespace bb::instant
