#pragma once
// The weighted pseudoinverse (2.6) through a factor of W, with a rank-revealing complete orthogonal
// decomposition so that rank deficiency is detected instead of inverted: for W = L L^T and
// A = J L^-T, the minimiser of 1/2 v^T W v subject to J v = b is v = L^-T A^# b. When A is rank
// deficient the solve switches to an SVD of A (the minimum-norm least-squares solution, and the
// singular values for the report). The null-space projection (2.8) is the same problem about a
// preferred velocity.
#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "rikc/types.hpp"

namespace bb::instant {

struct PseudoinverseInfo {
  int rank = 0;                     ///< numerical rank of J W^-1/2
  double smallest_pivot = 0.0;      ///< |R_mm| of its pivoted QR (the m-th singular value when rank deficient)
  double largest_pivot = 0.0;       ///< |R_11| (the largest singular value when rank deficient)
  bool positive_definite_weight = true;
};

/// A reusable workspace: factor once per (J, W), then solve for any number of right-hand sides.
/// Allocation free for the bounded sizes of rikc/types.hpp.
class WeightedPseudoinverse {
 public:
  /// Factors W = L L^T and the complete orthogonal decomposition of J L^-T, keeping a copy of J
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
  Eigen::CompleteOrthogonalDecomposition<TaskJacobian> cod_;
  Eigen::JacobiSVD<TaskJacobian> svd_;  // the rank-deficient path
  bool rank_deficient_ = false;
  TaskJacobian J_;       // the J of the last factor(), for solve_about
  bool factored_ = false;
  PseudoinverseInfo info_;
};

}  // namespace bb::instant
