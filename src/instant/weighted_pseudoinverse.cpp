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
// before it. False (and nothing decided) unless A is well conditioned: cond_1(R) = |R|_1 |R^-1|_1
// (R^-1 by back substitution; cond_1 of R is within a factor m of A's 2-norm condition number)
// below 1 / (10 m rank_tolerance), so that every A within a factor 10 of the rank tolerance (and
// every A whose rows differ in scale enough to hide a small singular value from the diagonal of R)
// is left to the pivoted decomposition, which decides its rank as before.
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
  // |R|_1 and |R^-1|_1, column by column (column j of R^-1 solves R x = e_j: back substitution)
  double norm_r = 0.0, norm_inverse = 0.0;
  for (Eigen::Index j = 0; j < m; ++j) {
    double column = 0.0, inverse_column = 0.0;
    for (Eigen::Index i = 0; i <= j; ++i) column += std::abs(r_(i, j));
    for (Eigen::Index i = j; i >= 0; --i) {
      double x = i == j ? 1.0 : 0.0;
      for (Eigen::Index l = i + 1; l <= j; ++l) x -= r_(i, l) * inverse_[l];
      inverse_[i] = x / r_(i, i);
      inverse_column += std::abs(inverse_[i]);
    }
    norm_r = std::max(norm_r, column);
    norm_inverse = std::max(norm_inverse, inverse_column);
  }
  const double condition = norm_r * norm_inverse;
  if (!(condition * 10.0 * static_cast<double>(m) * rank_tolerance < 1.0)) return false;
  info_.rank = static_cast<int>(m);
  info_.largest_pivot = largest;
  info_.smallest_pivot = smallest;
  return true;
}

void WeightedPseudoinverse::solve(const TaskVector& b, JointVector& v) const {
  if (!factored_) throw InvalidInput("WeightedPseudoinverse: solve before factor()");
  if (!info_.positive_definite_weight)
    throw InvalidInput("WeightedPseudoinverse: solve after a factor() whose W was not positive definite");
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
