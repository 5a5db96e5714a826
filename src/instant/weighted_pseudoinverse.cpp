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
  svd_.compute(at_, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& s = svd_.singularValues();
  info_.largest_singular = s.size() ? s[0] : 0.0;
  info_.smallest_singular = s.size() ? s[s.size() - 1] : 0.0;
  int rank = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i)
    if (s[i] > rank_tolerance * info_.largest_singular) ++rank;
  info_.rank = rank;
  return info_;
}

void WeightedPseudoinverse::solve(const TaskVector& b, JointVector& v) const {
  // A = (L^-1 J^T)^T = V S U^T, A^# = U S^-1 V^T; v = L^-T A^# b
  const auto& s = svd_.singularValues();
  TaskVector w = svd_.matrixV().transpose() * b;
  for (Eigen::Index i = 0; i < s.size(); ++i) w[i] = i < info_.rank ? w[i] / s[i] : 0.0;
  v.noalias() = svd_.matrixU() * w;
  llt_.matrixU().solveInPlace(v);  // L^-T
}

void WeightedPseudoinverse::solve_about(const TaskVector& b, const JointVector& v_preferred, JointVector& v) const {
  TaskVector r = b;
  r.noalias() -= (*J_) * v_preferred;
  solve(r, v);
  v += v_preferred;
}

}  // namespace bb::instant
