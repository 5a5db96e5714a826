#include "instant/weighted_pseudoinverse.hpp"

namespace bb::instant {

PseudoinverseInfo WeightedPseudoinverse::factor(const TaskJacobian& J, const JointMatrix& W, double rank_tolerance) {
  J_ = J;
  factored_ = true;
  info_ = PseudoinverseInfo{};
  rank_deficient_ = false;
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
  rank_deficient_ = info_.rank < J.rows();
  if (rank_deficient_) {
    svd_.compute(a_, Eigen::ComputeThinU | Eigen::ComputeThinV);
    svd_.setThreshold(rank_tolerance);
    const auto& sv = svd_.singularValues();
    info_.largest_pivot = sv.size() ? sv[0] : 0.0;
    info_.smallest_pivot = sv.size() ? sv[sv.size() - 1] : 0.0;
    info_.rank = static_cast<int>(svd_.rank());
  }
  return info_;
}

void WeightedPseudoinverse::solve(const TaskVector& b, JointVector& v) const {
  if (!factored_) throw InvalidInput("WeightedPseudoinverse: solve before factor()");
  if (rank_deficient_)
    v = svd_.solve(b);
  else
    v = cod_.solve(b);  // A^# b
  llt_.matrixU().solveInPlace(v);  // L^-T
}

void WeightedPseudoinverse::solve_about(const TaskVector& b, const JointVector& v_preferred, JointVector& v) const {
  TaskVector r = b;
  if (!factored_) throw InvalidInput("WeightedPseudoinverse: solve_about before factor()");
  r.noalias() -= J_ * v_preferred;
  solve(r, v);
  v += v_preferred;
}

}  // namespace bb::instant
