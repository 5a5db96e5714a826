#include "instant/weighted_pseudoinverse.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bb::instant {

PseudoinverseInfo WeightedPseudoinverse::factor(const TaskJacobian& J, const JointMatrix& W, double rank_tolerance) {
  J_ = J;
  factored_ = true;
  info_ = PseudoinverseInfo{};
  rank_deficient_ = false;
  orthogonal_ = false;
  llt_.compute(W);
  if (llt_.info() != Eigen::Success) {
    info_.positive_definite_weight = false;
    return info_;
  }
  at_ = J.transpose();
  llt_.matrixL().solveInPlace(at_);  // L^-1 J^T
  orthogonal_ = factor_orthogonal(rank_tolerance);
  if (orthogonal_) return info_;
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

// A^T = at_ = Q R by classical Gram-Schmidt, each column orthogonalised twice against the ones
// before it. False (and nothing decided) where a |R_jj| is below rank_tolerance times the largest
// or not finite: the pivoted decomposition decides the rank then.
bool WeightedPseudoinverse::factor_orthogonal(double rank_tolerance) {
  const Eigen::Index n = at_.rows(), m = at_.cols();
  if (m == 0 || m > n) return false;
  q_.resize(n, m);
  r_.setZero(m, m);
  double largest = 0.0, smallest = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < m; ++j) {
    q_.col(j) = at_.col(j);
    for (int pass = 0; pass < 2; ++pass)
      for (Eigen::Index i = 0; i < j; ++i) {
        const double c = q_.col(i).dot(q_.col(j));
        q_.col(j) -= c * q_.col(i);
        r_(i, j) += c;
      }
    const double norm = q_.col(j).norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) return false;
    r_(j, j) = norm;
    q_.col(j) /= norm;
    largest = std::max(largest, norm);
    smallest = std::min(smallest, norm);
  }
  if (!(smallest > rank_tolerance * largest)) return false;
  info_.rank = static_cast<int>(m);
  info_.largest_pivot = largest;
  info_.smallest_pivot = smallest;
  return true;
}

void WeightedPseudoinverse::solve(const TaskVector& b, JointVector& v) const {
  if (!factored_) throw InvalidInput("WeightedPseudoinverse: solve before factor()");
  if (orthogonal_) {
    // A v' = b with v' in the range of A^T: v' = Q y, R^T y = b (forward substitution)
    const Eigen::Index m = r_.rows();
    TaskVector y(m);
    for (Eigen::Index j = 0; j < m; ++j) {
      double s = b[j];
      for (Eigen::Index i = 0; i < j; ++i) s -= r_(i, j) * y[i];
      y[j] = s / r_(j, j);
    }
    v.noalias() = q_ * y;
    llt_.matrixU().solveInPlace(v);  // L^-T
    return;
  }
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
