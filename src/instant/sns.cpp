#include "instant/sns.hpp"

#include <cmath>
#include <limits>

namespace bb::instant {
namespace {
bool in_mask(CoordinateMask m, int i) { return (m >> i) & 1u; }
}  // namespace

PseudoinverseInfo SnsSolver::reduce(const SnsProblem& p, CoordinateMask saturated, const JointVector& fixed) {
  const TaskJacobian& J = *p.J;
  const JointMatrix& W = *p.W;
  const auto n = static_cast<int>(J.cols());
  const auto m = static_cast<int>(J.rows());
  free_count_ = 0;
  for (int i = 0; i < n; ++i)
    if (!in_mask(saturated, i)) free_index_[free_count_++] = i;
  const int nf = free_count_;
  Jf_.resize(m, nf);
  Wff_.resize(nf, nf);
  for (int a = 0; a < nf; ++a) {
    Jf_.col(a) = J.col(free_index_[a]);
    for (int b = 0; b < nf; ++b) Wff_(a, b) = W(free_index_[a], free_index_[b]);
  }
  PseudoinverseInfo info = pinv_.factor(Jf_, Wff_, rank_tolerance);
  if (!info.positive_definite_weight) return info;

  // Right-hand side of the free problem with the saturated velocities moved over: xdot - J_s v_s.
  b_.setZero(m);
  // Preferred free velocity p_f = qN_f - W_ff^-1 W_fs (v_s - qN_s).
  pref_.resize(nf);
  tmp_.resize(nf);
  for (int a = 0; a < nf; ++a) pref_[a] = p.preferred ? (*p.preferred)[free_index_[a]] : 0.0;
  tmp_.setZero(nf);
  for (int j = 0; j < n; ++j) {
    if (!in_mask(saturated, j)) continue;
    const double ds = fixed[j] - (p.preferred ? (*p.preferred)[j] : 0.0);
    b_.noalias() -= J.col(j) * fixed[j];
    for (int a = 0; a < nf; ++a) tmp_[a] += W(free_index_[a], j) * ds;
  }
  pinv_.weight_solve_in_place(tmp_);
  pref_ -= tmp_;
  // a = J_f^# xdot, c = J_f^# (-J_s v_s - J_f p_f) + p_f
  pinv_.solve(*p.xdot, a_);
  pinv_.solve_about(b_, pref_, c_);
  return info;
}

SnsResult SnsSolver::solve(const SnsProblem& p, JointVector& qdot) {
  const auto n = static_cast<int>(p.J->cols());
  const auto m = static_cast<int>(p.J->rows());
  SnsResult result;
  result.saturated = p.presaturated;
  fixed_.setZero(n);
  for (int i = 0; i < n; ++i)
    if (in_mask(p.presaturated, i)) fixed_[i] = (*p.presaturated_velocity)[i];
  result.task_scale = 0.0;

  for (int iter = 0; iter <= n; ++iter) {
    result.iterations = iter + 1;
    result.last = reduce(p, result.saturated, fixed_);
    if (!result.last.positive_definite_weight) {
      result.status = SnsStatus::kBadWeight;
      return result;
    }
    if (result.last.rank < m) {
      result.status = SnsStatus::kInfeasible;
      return result;
    }
    // Task scaling factor (Flacco et al. 2015, Alg. 2) and the most critical coordinate.
    double s_max = std::numeric_limits<double>::infinity(), s_min = -std::numeric_limits<double>::infinity();
    int critical_upper = -1, critical_lower = -1;  // argmin s_max, argmax s_min
    for (int k = 0; k < free_count_; ++k) {
      const int i = free_index_[k];
      const double lo = (*p.lower)[i] - velocity_tolerance - c_[k];
      const double hi = (*p.upper)[i] + velocity_tolerance - c_[k];
      double smin, smax;
      if (a_[k] > 0.0) {
        smin = lo / a_[k], smax = hi / a_[k];
      } else if (a_[k] < 0.0) {
        smin = hi / a_[k], smax = lo / a_[k];
      } else {
        const bool ok = lo <= 0.0 && hi >= 0.0;
        smin = ok ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
        smax = ok ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
      }
      if (smax < s_max) s_max = smax, critical_upper = i;
      if (smin > s_min) s_min = smin, critical_lower = i;
    }
    const double scale = (s_min > s_max || s_max < 0.0) ? 0.0 : std::min(s_max, 1.0);
    if (scale > result.task_scale) result.task_scale = scale;
    if (s_max >= 1.0 && s_min <= 1.0) {  // every bound holds with the full task
      qdot = fixed_;
      for (int k = 0; k < free_count_; ++k) qdot[free_index_[k]] = a_[k] + c_[k];
      result.status = SnsStatus::kFeasible;
      result.task_scale = 1.0;
      return result;
    }
    const int critical = s_max < 1.0 ? critical_upper : critical_lower;
    if (critical < 0) break;
    // Saturate the most critical coordinate at the bound its full-task velocity breaks.
    int kc = 0;
    while (free_index_[kc] != critical) ++kc;
    const double v = a_[kc] + c_[kc];
    fixed_[critical] = v > (*p.upper)[critical] ? (*p.upper)[critical] : (*p.lower)[critical];
    result.saturated |= (1u << critical);
  }
  result.status = SnsStatus::kInfeasible;
  return result;
}

PseudoinverseInfo SnsSolver::solve_fixed(const TaskJacobian& J, const JointMatrix& W, const TaskVector& b,
                                         CoordinateMask saturated, const JointVector& fixed, JointVector& qdot) {
  SnsProblem p;
  p.J = &J;
  p.W = &W;
  p.xdot = &b;
  PseudoinverseInfo info = reduce(p, saturated, fixed);
  qdot = fixed;
  if (!info.positive_definite_weight) return info;
  for (int k = 0; k < free_count_; ++k) qdot[free_index_[k]] = a_[k] + c_[k];
  return info;
}

}  // namespace bb::instant
