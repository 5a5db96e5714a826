#include "instant/weighted_pseudoinverse.hpp"

namespace bb::instant {

PseudoinverseInfo WeightedPseudoinverse::factor(const TaskJacobian& J, const JointMatrix& W, double rank_tolerance) {
  J_ = &J;
  info_ = PseudoinverseInfo{};
  llt_.compute(W);
  if (llt_.info() != Eigen::Success) {
    info_.positive_definite_weight = false;
    return info_;
  }
  at_ = J.transpose();
  llt_.matrixL().solveInPlace(at_);  // L^-1 J^T
  a_ = at_.transpose();
  cod_.setThreshold(rank_tolerance);
  cod_.compute(a_);
  const auto& qr = cod_.matrixQTZ();
  const Eigen::Index k = std::min(qr.rows(), qr.cols());
  info_.largest_pivot = k ? std::abs(qr(0, 0)) : 0.0;
  info_.smallest_pivot = k ? std::abs(qr(k - 1, k - 1)) : 0.0;
  info_.rank = static_cast<int>(cod_.rank());
  return info_;
}

void WeightedPseudoinverse::solve(const TaskVector& b, JointVector& v) const {
  v = cod_.solve(b);               // A^# b: the minimum-norm least-squares solution
  llt_.matrixU().solveInPlace(v);  // L^-T
}

void WeightedPseudoinverse::solve_about(const TaskVector& b, const JointVector& v_preferred, JointVector& v) const {
  TaskVector r = b;
  r.noalias() -= (*J_) * v_preferred;
  solve(r, v);
  v += v_preferred;
}

}  // namespace bb::instant
