#include "arms/planar_3r_vsa/rikc_coregular_values.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <tuple>

#include "rikc/forward_map.hpp"

namespace bb::arms {

namespace {

constexpr double kTimeTolerance = 1e-14;  // a coregular time located to this
constexpr double kSlopeStep = 1e-6;        // central difference of (4.8) in t
constexpr double kLimitStep = 1e-5;        // psi* +- this approximates the singularity (Sec. 4.3.4)
constexpr double kCrossingStep = 1e-6;     // the crossing direction from a path this far past t*
constexpr double kSingularRatio = 1e-6;    // sigma_min / sigma_max at a located singularity

struct Aligned {
  int i, j, k;  // t_j = alpha t_i; joint k independent
};

Aligned aligned_joints(TwistAlignment alignment) {
  const bool a = alignment == TwistAlignment::kAPlus || alignment == TwistAlignment::kAMinus;
  return a ? Aligned{1, 2, 0} : Aligned{0, 2, 1};  // a: t2 || t3; b: t1 || t3
}

Vector2 omega(const Vector2& r) { return {-r.y(), r.x()}; }

struct TaskPoint {
  Vector2 p;
  Eigen::Matrix2d C;
};

TaskPoint task_point(const rikc::TaskManipulationPath& task, double t) {
  TaskVector x;
  task.evaluate(t, x);
  TaskPoint out;
  out.p = Vector2(x[0], x[1]);
  out.C << x[2], x[3], x[3], x[4];
  return out;
}

// The 2R realisation condition (4.8), normalised to [-1, 1]: r_i^T C r_k / (|r_i| |r_k| tr C).
double realisation_condition(const RikcSelfMotionManifolds& manifolds, const TaskPoint& x, Elbow elbow,
                             TwistAlignment alignment) {
  const Eigen::Vector3d q = manifolds.alignment_configuration(x.p, elbow, alignment);
  const auto r = manifolds.moment_arms(q);
  const Aligned a = aligned_joints(alignment);
  const Vector2& ri = r[static_cast<size_t>(a.i)];
  const Vector2& rk = r[static_cast<size_t>(a.k)];
  return ri.dot(x.C * rk) / (ri.norm() * rk.norm() * x.C.trace());
}

double singular_value_ratio(const rikc::PlanarChain& chain, const rikc::TaskSpace& space, const JointVector& q) {
  TaskVector x;
  TaskJacobian J;
  rikc::forward_map(chain, space, q, x, &J);
  const Eigen::JacobiSVD<TaskJacobian> svd(J);
  const auto& s = svd.singularValues();
  return s[s.size() - 1] / s[0];
}

// Fills everything of a coregular value but its time's bookkeeping (t, elbow, case, slope, tangency).
void analyse(const RikcSelfMotionManifolds& manifolds, const rikc::TaskManipulationPath& task, RikcCoregularValue& v) {
  const rikc::PlanarChain& chain = manifolds.chain();
  const TaskPoint x = task_point(task, v.t);
  TaskVector xv;
  task.evaluate(v.t, xv);
  v.q_p = manifolds.alignment_configuration(x.p, v.elbow, v.alignment);
  v.psi = v.q_p.sum();
  v.manifold_below = manifolds.manifold_id(x.p, v.elbow, v.psi - 1e-6);
  v.manifold_above = manifolds.manifold_id(x.p, v.elbow, v.psi + 1e-6);
  const Aligned a = aligned_joints(v.alignment);
  v.aligned_i = a.i;
  v.aligned_j = a.j;
  v.independent = a.k;
  const auto r = manifolds.moment_arms(v.q_p);
  const Vector2& ri = r[static_cast<size_t>(a.i)];
  const Vector2& rj = r[static_cast<size_t>(a.j)];
  const Vector2& rk = r[static_cast<size_t>(a.k)];
  v.alpha = rj.dot(ri) / ri.squaredNorm();  // t_j = alpha t_i (4.3)
  // the 2R synthesis: C = q_cc t_i t_i^T + q_ck t_k t_k^T, r_i ⊥ t_i and r_k ⊥ t_k
  v.combined_compliance = rk.dot(x.C * rk) / std::pow(rk.dot(omega(ri)), 2);
  v.independent_compliance = ri.dot(x.C * ri) / std::pow(ri.dot(omega(rk)), 2);
  const int ci = 3 + a.i, cj = 3 + a.j;
  const double qcc = v.combined_compliance, a2 = v.alpha * v.alpha;
  // (4.11)-(4.13)
  v.psi_c_min = std::max(chain.lower_limit(ci) / qcc, 1.0 - a2 * chain.upper_limit(cj) / qcc);
  v.psi_c_max = std::min(chain.upper_limit(ci) / qcc, 1.0 - a2 * chain.lower_limit(cj) / qcc);
  // Sec. 4.3.4: the compliances a step to either side of psi* approximate the singularity on
  // q(psi_c); 1 / cond(J) is then minimised over psi_c about it.
  JointVector below, above;
  double psi_c0 = 0.5 * (v.psi_c_min + v.psi_c_max);
  if (manifolds.configuration(xv, v.elbow, v.psi - kLimitStep, below) &&
      manifolds.configuration(xv, v.elbow, v.psi + kLimitStep, above))
    psi_c0 = 0.5 * (below[ci] + above[ci]) / qcc;
  const double half = 0.05 * std::max(1.0, std::abs(psi_c0));
  const auto ratio = [&](double psi_c) {
    return singular_value_ratio(chain, task.space(), compliance_self_motion(v, psi_c));
  };
  boost::uintmax_t iterations = 200;
  auto [psi_c, value] = boost::math::tools::brent_find_minima(ratio, psi_c0 - half, psi_c0 + half, 52, iterations);
  if (value > kSingularRatio) {  // not singular there: the start was poor; search ten times as wide
    iterations = 200;
    std::tie(psi_c, value) = boost::math::tools::brent_find_minima(ratio, psi_c0 - 10 * half, psi_c0 + 10 * half, 52, iterations);
  }
  v.singularity_located = value <= kSingularRatio;
  v.psi_c_singular = psi_c;
  v.singular_value_ratio = value;
  v.singular = compliance_self_motion(v, psi_c);
  v.feasible = v.psi_c_min < psi_c && psi_c < v.psi_c_max && manifolds.within_limits(v.singular);
  // the path psi = psi*(t) + (t - t*) (u = 1) a step from t*
  const double tau = v.t < 1.0 - kCrossingStep ? kCrossingStep : -kCrossingStep;
  TaskVector x_after;
  task.evaluate(v.t + tau, x_after);
  const double psi_after = manifolds.alignment_configuration(Vector2(x_after[0], x_after[1]), v.elbow, v.alignment).sum();
  JointVector crossing;
  if (manifolds.configuration(x_after, v.elbow, psi_after + tau, crossing))
    v.upper_branch_rises = crossing[ci] / qcc > psi_c;  // u = 1 on either side of t*
}

}  // namespace

JointVector compliance_self_motion(const RikcCoregularValue& value, double psi_c) {
  JointVector q(6);
  q.head<3>() = value.q_p;
  q[3 + value.independent] = value.independent_compliance;
  q[3 + value.aligned_i] = psi_c * value.combined_compliance;                                        // (4.9)
  q[3 + value.aligned_j] = (1.0 - psi_c) * value.combined_compliance / (value.alpha * value.alpha);  // (4.10)
  return q;
}

std::vector<RikcCoregularValue> rikc_coregular_values(const RikcSelfMotionManifolds& manifolds,
                                                      const rikc::TaskManipulationPath& task,
                                                      const RikcCoregularSearchOptions& options) {
  if (options.samples < 3) throw InvalidInput("coregular values: samples must be at least 3, got " + std::to_string(options.samples));
  if (!(options.tangency_tolerance >= 0.0))
    throw InvalidInput("coregular values: tangency_tolerance must be non-negative");
  const int n = options.samples;
  std::vector<double> times(static_cast<size_t>(n));
  std::vector<TaskPoint> points(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    times[static_cast<size_t>(j)] = static_cast<double>(j) / (n - 1);
    points[static_cast<size_t>(j)] = task_point(task, times[static_cast<size_t>(j)]);
    manifolds.require_dexterous(points[static_cast<size_t>(j)].p, times[static_cast<size_t>(j)]);
  }
  std::vector<RikcCoregularValue> out;
  for (const Elbow elbow : {Elbow::kUp, Elbow::kDown}) {
    for (int c = 0; c < 4; ++c) {
      const auto alignment = static_cast<TwistAlignment>(c);
      const auto g = [&](double t) { return realisation_condition(manifolds, task_point(task, t), elbow, alignment); };
      std::vector<double> values(static_cast<size_t>(n));
      for (int j = 0; j < n; ++j)
        values[static_cast<size_t>(j)] = realisation_condition(manifolds, points[static_cast<size_t>(j)], elbow, alignment);
      std::vector<std::pair<double, bool>> roots;  // (t, tangency)
      const auto bisect = [&](double a, double b) {
        boost::uintmax_t iterations = 200;
        const auto [lo, hi] = boost::math::tools::toms748_solve(
            g, a, b, [](double u, double w) { return std::abs(w - u) < kTimeTolerance; }, iterations);
        return 0.5 * (lo + hi);
      };
      for (int j = 0; j < n; ++j) {
        const double gj = values[static_cast<size_t>(j)];
        if (gj == 0.0) {
          roots.emplace_back(times[static_cast<size_t>(j)], false);
          continue;
        }
        if (j + 1 < n) {
          const double gn = values[static_cast<size_t>(j + 1)];
          if (gn != 0.0 && (gj < 0.0) != (gn < 0.0)) roots.emplace_back(bisect(times[static_cast<size_t>(j)], times[static_cast<size_t>(j + 1)]), false);
        }
        // a local extremum towards zero without a sign change: a tangency, or two roots in one interval
        if (j == 0 || j + 1 == n) continue;
        const double gp = values[static_cast<size_t>(j - 1)], gn = values[static_cast<size_t>(j + 1)];
        const double s = gj > 0.0 ? 1.0 : -1.0;
        if (!(s * gp > 0.0 && s * gn > 0.0 && s * gj <= s * gp && s * gj <= s * gn)) continue;
        boost::uintmax_t iterations = 200;
        const auto [tm, gm] = boost::math::tools::brent_find_minima([&](double t) { return s * g(t); },
                                                                    times[static_cast<size_t>(j - 1)],
                                                                    times[static_cast<size_t>(j + 1)], 52, iterations);
        if (gm < 0.0) {
          roots.emplace_back(bisect(times[static_cast<size_t>(j - 1)], tm), false);
          roots.emplace_back(bisect(tm, times[static_cast<size_t>(j + 1)]), false);
        } else if (gm <= options.tangency_tolerance) {
          roots.emplace_back(tm, true);
        }
      }
      for (const auto& [t, tangency] : roots) {
        RikcCoregularValue v;
        v.t = t;
        v.elbow = elbow;
        v.alignment = alignment;
        v.tangency = tangency;
        if (!tangency) {
          const double a = std::max(0.0, t - kSlopeStep), b = std::min(1.0, t + kSlopeStep);
          v.slope = (g(b) - g(a)) / (b - a);
        }
        analyse(manifolds, task, v);
        out.push_back(v);
      }
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const RikcCoregularValue& a, const RikcCoregularValue& b) {
    if (a.t != b.t) return a.t < b.t;
    if (a.elbow != b.elbow) return a.elbow < b.elbow;
    return a.alignment < b.alignment;
  });
  return out;
}

}  // namespace bb::arms
