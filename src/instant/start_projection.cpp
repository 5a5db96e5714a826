#include "instant/start_projection.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "instant/weighted_pseudoinverse.hpp"
#include "rikc/forward_map.hpp"

namespace bb::instant {
namespace {
std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
  return buf;
}
StartProjection failed(StartProjection out, ProjectionStatus status, std::string message) {
  out.status = status;
  out.message = std::move(message);
  return out;
}

}  // namespace

const char* to_string(ProjectionStatus status) {
  switch (status) {
    case ProjectionStatus::kProjected: return "projected";
    case ProjectionStatus::kGuessOutsideLimits: return "guess outside limits";
    case ProjectionStatus::kNotConverged: return "not converged";
    case ProjectionStatus::kStalled: return "stalled";
    case ProjectionStatus::kLeftLimits: return "left limits";
    case ProjectionStatus::kTooFar: return "too far";
  }
  return "?";
}

StartProjection project_onto_task(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task, double t,
                                  const JointVector& q_guess, const ProjectionOptions& options) {
  TaskVector xt;
  task.evaluate(t, xt, nullptr);
  StartProjection p = project_onto_task_point(chain, task.space(), xt, q_guess, options, "t = " + format("%.6g", t));
  if (!p.ok()) throw InvalidInput(p.message);
  return p;
}

namespace {
// The forward map's domain: every joint compliance positive (the actuator map (2.1) takes its log).
bool in_domain(const rikc::PlanarChain& chain, const JointVector& q) {
  if (!chain.has_vsa()) return true;
  for (int i = chain.kinematic_joints(); i < chain.joint_coordinates(); ++i)
    if (!(q[i] > 0.0)) return false;
  return true;
}
}  // namespace

StartProjection project_onto_task_point(const rikc::PlanarChain& chain, const rikc::TaskSpace& space,
                                        const TaskVector& xt, const JointVector& q_guess,
                                        const ProjectionOptions& options, const std::string& where) {
  const int n = chain.joint_coordinates();
  if (q_guess.size() != n)
    throw InvalidInput("start: expected " + std::to_string(n) + " joint coordinates, got " +
                       std::to_string(q_guess.size()));
  rikc::check_compatible(chain, space);
  StartProjection out;
  for (int i = 0; i < n; ++i)
    if (q_guess[i] < chain.lower_limit(i) || q_guess[i] > chain.upper_limit(i))
      return failed(out, ProjectionStatus::kGuessOutsideLimits,
                    options.subject + ": " + chain.coordinate_name(i) + " = " + format("%.6g", q_guess[i]) + " is outside its limits [" +
                        format("%.6g, %.6g]", chain.lower_limit(i), chain.upper_limit(i)));
  TaskVector x, e;
  TaskJacobian J;
  const JointMatrix I = JointMatrix::Identity(n, n);
  WeightedPseudoinverse pinv;
  JointVector q = q_guess, delta;
  rikc::forward_map(chain, space, q, x, &J);
  rikc::task_difference(space, x, xt, e);
  out.initial_task_error = e.norm();
  for (int it = 0; e.lpNorm<Eigen::Infinity>() > options.task_tolerance; ++it) {
    if (it == options.max_iterations)
      return failed(out, ProjectionStatus::kNotConverged,
                    options.subject + ": the projection onto the task at " + where + " does not converge (task error " +
                        format("%.3g", e.norm()) + " after " + std::to_string(it) +
                        " Newton steps): the task point is unreachable from this start or the start is singular");
    pinv.factor(J, I);
    TaskVector minus_e = -e;
    pinv.solve(minus_e, delta);  // minimum-norm Newton step
    // Backtracking: halve the step until the task error decreases.
    const double before = e.norm();
    double step = 1.0, after = before;
    JointVector trial;
    for (int k = 0; k < 30; ++k, step *= 0.5) {
      trial = q + step * delta;
      if (!in_domain(chain, trial)) continue;  // a joint compliance <= 0: no actuator map there, shorter step
      rikc::forward_map(chain, space, trial, x, nullptr);
      rikc::task_difference(space, x, xt, e);
      after = e.norm();
      if (after < before) break;
    }
    if (!(after < before)) {  // no descent: converged to rounding, or stuck
      rikc::forward_map(chain, space, q, x, &J);
      rikc::task_difference(space, x, xt, e);
      if (before <= 1e-10) break;
      return failed(out, ProjectionStatus::kStalled,
                    options.subject + ": the projection onto the task at " + where + " stalls at task error " + format("%.3g", before) +
                        ": the task point is unreachable from this start or the start is singular");
    }
    q = trial;
    rikc::forward_map(chain, space, q, x, &J);
    rikc::task_difference(space, x, xt, e);
    out.iterations = it + 1;
  }
  out.q = q;
  out.task_error = e.norm();
  out.distance = (q - q_guess).norm();
  for (int i = 0; i < n; ++i)
    if (q[i] < chain.lower_limit(i) || q[i] > chain.upper_limit(i))
      return failed(out, ProjectionStatus::kLeftLimits,
                    options.subject + ": projected onto the task, " + chain.coordinate_name(i) + " = " + format("%.6g", q[i]) +
                        " leaves its limits [" + format("%.6g, %.6g]", chain.lower_limit(i), chain.upper_limit(i)));
  if (out.distance > options.tolerance)
    return failed(out, ProjectionStatus::kTooFar,
                  options.subject + ": the configuration is " + format("%.4g", out.distance) + " from the task at " + where +
                      (options.subject == "start" ? " (start.projection_tolerance is " + format("%.4g", options.tolerance) +
                                                        "): give a start configuration on or near the task"
                                                  : " (more than " + format("%.4g", options.tolerance) + "): it is not on the task there"));
  return out;
}

void check_reachable(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task, int samples) {
  const int np = chain.kinematic_joints();
  double longest = 0.0;
  for (int i = 0; i < np; ++i) longest = std::max(longest, chain.link_length(i));
  const double reach = chain.reach();
  const double inner = std::max(0.0, 2.0 * longest - reach);  // dead zone radius of a planar chain
  TaskVector x;
  for (int k = 0; k < samples; ++k) {
    const double t = samples == 1 ? 0.0 : static_cast<double>(k) / (samples - 1);
    task.evaluate(t, x, nullptr);
    const double d = std::hypot(x[0], x[1]);
    if (d > reach)
      throw InvalidInput("task.motion: the point (" + format("%.6g, %.6g", x[0], x[1]) + ") at t = " + format("%.6g", t) +
                         " is out of reach (distance " + format("%.6g > reach %.6g)", d, reach));
    if (d < inner)
      throw InvalidInput("task.motion: the point (" + format("%.6g, %.6g", x[0], x[1]) + ") at t = " + format("%.6g", t) +
                         " is unreachable (distance " + format("%.6g < inner radius %.6g)", d, inner));
  }
}

}  // namespace bb::instant
