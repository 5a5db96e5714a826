#include "instant/instantaneous_planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "rikc/forward_map.hpp"
#include "rikc/jacobian_singular_values.hpp"

namespace bb::instant {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
bool in_mask(CoordinateMask m, int i) { return (m >> i) & 1u; }

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

}  // namespace

const char* to_string(TerminationReason reason) {
  switch (reason) {
    case TerminationReason::kCompleted: return "completed";
    case TerminationReason::kNoAdmissibleVelocity: return "no_admissible_velocity";
    case TerminationReason::kSingular: return "singular";
    case TerminationReason::kStepUnderflow: return "step_underflow";
    case TerminationReason::kMaxSteps: return "max_steps";
    case TerminationReason::kTerminated: return "terminated";
  }
  return "?";
}

void InstantaneousOptions::validate() const {
  auto positive = [](double v, const char* key) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw InvalidInput(std::string("planner.") + key + ": expected a positive number, got " + std::to_string(v));
  };
  positive(max_step, "max_step");
  positive(initial_step, "initial_step");
  positive(min_step, "min_step");
  positive(relative_tolerance, "relative_tolerance");
  positive(absolute_tolerance, "absolute_tolerance");
  positive(task_tolerance, "task_tolerance");
  positive(newton_tolerance, "newton_tolerance");
  positive(event_tolerance, "event_tolerance");
  if (!(max_condition > 1.0) || !std::isfinite(max_condition))  // cond(J) >= 1 always
    throw InvalidInput("planner.max_condition: expected a finite number above 1 (cond(J) >= 1), got " + std::to_string(max_condition));
  positive(rank_tolerance, "rank_tolerance");
  if (!(newton_tolerance < task_tolerance))
    throw InvalidInput("planner.newton_tolerance: must be below planner.task_tolerance");
  if (!(min_step < max_step)) throw InvalidInput("planner.min_step: must be below planner.max_step");
  if (max_newton_iterations < 1) throw InvalidInput("planner.max_newton_iterations: expected at least 1");
  if (max_steps < 1) throw InvalidInput("planner.max_steps: expected at least 1");
  if (!std::isfinite(t_start) || !std::isfinite(t_stop) || t_start == t_stop)
    throw InvalidInput("planner: t_start and t_stop must be finite and differ");
}

InstantaneousPlanner::InstantaneousPlanner(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                                           InstantaneousOptions options)
    : chain_(chain), task_(task), options_(std::move(options)) {
  options_.validate();
  rikc::check_compatible(chain_, task_.space());
  direction_ = options_.t_stop > options_.t_start ? 1.0 : -1.0;
  const int n = chain_.joint_coordinates();
  lower_limit_.resize(n);
  upper_limit_.resize(n);
  for (int i = 0; i < n; ++i) {
    lower_limit_[i] = chain_.lower_limit(i);
    upper_limit_[i] = chain_.upper_limit(i);
  }
  for (const auto& p : options_.presaturated) {
    if (p.coordinate < 0 || p.coordinate >= n)
      throw InvalidInput("planner.presaturated: coordinate " + std::to_string(p.coordinate) + " is not in [0, " +
                         std::to_string(n) + ")");
    if (!std::isfinite(p.upper ? upper_limit_[p.coordinate] : lower_limit_[p.coordinate]))
      throw InvalidInput("planner.presaturated: " + chain_.coordinate_name(p.coordinate) + " has no " +
                         (p.upper ? "upper" : "lower") + " limit");
    presaturated_ |= (1u << p.coordinate);
  }
  sns_.rank_tolerance = options_.rank_tolerance;
  zero_.setZero(n);
}

bool InstantaneousPlanner::compliances_positive(const JointVector& q) const {
  if (!chain_.has_vsa()) return true;
  const int np = chain_.kinematic_joints();
  for (int i = np; i < 2 * np; ++i)
    if (!(q[i] > 0.0)) return false;
  return true;
}

SnsResult InstantaneousPlanner::admissible_velocity(double t, const JointVector& q, double h, JointVector& qdot) {
  const int n = chain_.joint_coordinates();
  rikc::forward_map(chain_, task_.space(), q, x_, &J_);
  rikc::weighting_matrix(chain_, options_.criterion, q, W_);
  task_.evaluate(t, xt_, &xdot_);
  xdot_ *= direction_;  // velocity in tau = direction * t
  lower_.resize(n);
  upper_.resize(n);
  fixed_.setZero(n);
  for (int i = 0; i < n; ++i) {  // (2.9)
    lower_[i] = std::isfinite(lower_limit_[i]) ? (lower_limit_[i] - q[i]) / h : -kInf;
    upper_[i] = std::isfinite(upper_limit_[i]) ? (upper_limit_[i] - q[i]) / h : kInf;
  }
  for (const auto& p : options_.presaturated) fixed_[p.coordinate] = 0.0;
  SnsProblem problem;
  problem.J = &J_;
  problem.W = &W_;
  problem.xdot = &xdot_;
  problem.lower = &lower_;
  problem.upper = &upper_;
  problem.presaturated = presaturated_;
  problem.presaturated_velocity = &fixed_;
  SnsResult r = sns_.solve(problem, qdot);
  if (r.status == SnsStatus::kFeasible) qdot *= direction_;
  return r;
}

// u = dq/dtau with the saturated coordinates at `fixed`; false when rank(J S) < m.
bool InstantaneousPlanner::velocity(double t, const JointVector& q, CoordinateMask saturated, const JointVector& fixed,
                                    JointVector& u, double& cost_rate) {
  if (!compliances_positive(q)) return false;  // a trial point past q_c = 0: no actuator map there
  rikc::forward_map(chain_, task_.space(), q, x_, &J_);
  rikc::weighting_matrix(chain_, options_.criterion, q, W_);
  task_.evaluate(t, xt_, &xdot_);
  xdot_ *= direction_;
  const PseudoinverseInfo info = sns_.solve_fixed(J_, W_, xdot_, saturated, fixed, u);
  if (!info.positive_definite_weight || info.rank < J_.rows()) return false;
  cost_rate = 0.5 * u.dot(W_ * u);  // G_inst (2.4)
  return std::isfinite(cost_rate);
}

bool InstantaneousPlanner::correct(double t, JointVector& q, CoordinateMask saturated) {
  const auto& space = task_.space();
  task_.evaluate(t, xt_, nullptr);
  for (int it = 0; it <= options_.max_newton_iterations; ++it) {
    rikc::forward_map(chain_, space, q, x_, &J_);
    rikc::task_difference(space, x_, xt_, e_);
    if (!compliances_positive(q)) return false;  // a Newton iterate past q_c = 0: no actuator map there
    if (e_.lpNorm<Eigen::Infinity>() <= options_.newton_tolerance) return true;
    if (it == options_.max_newton_iterations) break;
    rikc::weighting_matrix(chain_, options_.criterion, q, W_);
    e_ = -e_;
    const PseudoinverseInfo info = sns_.solve_fixed(J_, W_, e_, saturated, zero_, delta_);
    if (!info.positive_definite_weight || info.rank < J_.rows()) return false;
    q += delta_;
  }
  return e_.norm() <= options_.task_tolerance;
}

double InstantaneousPlanner::task_error(double t, const JointVector& q) {
  task_.evaluate(t, xt_, nullptr);
  rikc::forward_map(chain_, task_.space(), q, x_, nullptr);
  rikc::task_difference(task_.space(), x_, xt_, e_);
  return e_.norm();
}

double InstantaneousPlanner::condition(const JointVector& q) {
  rikc::forward_map(chain_, task_.space(), q, x_, &J_);
  const double relative_singular = rikc::relative_smallest_singular_value(J_);
  return relative_singular > 0.0 ? 1.0 / relative_singular : kInf;
}

InstantaneousResult InstantaneousPlanner::plan(const JointVector& q0, const TerminationCondition& stop) {
  const int n = chain_.joint_coordinates();
  const double t0 = options_.t_start, t1 = options_.t_stop;
  if (q0.size() != n)
    throw InvalidInput("start: expected " + std::to_string(n) + " joint coordinates, got " + std::to_string(q0.size()));
  if (!q0.allFinite()) throw InvalidInput("start: the configuration has a non-finite coordinate");
  for (int i = 0; i < n; ++i)
    if (q0[i] < lower_limit_[i] || q0[i] > upper_limit_[i])
      throw InvalidInput("start: " + chain_.coordinate_name(i) + " = " + format("%.6g", q0[i]) + " is outside its limits [" +
                         format("%.6g, %.6g]", lower_limit_[i], upper_limit_[i]));
  JointVector q = q0;
  const double e0 = task_error(t0, q);
  if (!(e0 <= 1e-6))
    throw InvalidInput("start: the configuration misses the task at t = " + format("%.6g", t0) + " by " +
                       format("%.3g", e0) + " (more than 1e-6): project it onto the task first");
  for (const auto& p : options_.presaturated) {
    const double lim = p.upper ? upper_limit_[p.coordinate] : lower_limit_[p.coordinate];
    if (std::abs(q[p.coordinate] - lim) > 1e-9)
      throw InvalidInput("planner.presaturated: " + chain_.coordinate_name(p.coordinate) + " = " +
                         format("%.9g is not at its limit %.9g", q[p.coordinate], lim));
    q[p.coordinate] = lim;
  }
  if (!correct(t0, q, presaturated_))
    throw InvalidInput("start: the Newton correction onto the task does not converge (singular start?)");

  InstantaneousResult result;
  auto& samples = result.samples;
  samples.reserve(static_cast<size_t>(std::abs(t1 - t0) / options_.max_step) * 2 + 64);
  auto make_sample = [&](double t, const JointVector& qs, CoordinateMask sat) {
    PathSample s;
    s.t = t;
    s.q = qs;
    rikc::actuator_map(chain_, qs, s.phi);
    s.condition = condition(qs);
    s.saturated = sat;
    result.max_task_error = std::max(result.max_task_error, task_error(t, qs));
    return s;
  };

  double t = t0;
  samples.push_back(make_sample(t, q, presaturated_));
  result.t_end = t0;
  if (!(samples.back().condition <= options_.max_condition)) {  // no velocity (2.6) is defined there
    result.reason = TerminationReason::kSingular;
    result.message = "the start is singular at t = " + format("%.6g", t0) + ": cond(J) = " +
                     format("%.3g", samples.back().condition) + " is above planner.max_condition = " +
                     format("%.3g", options_.max_condition) + " (a task point at the workspace boundary?)";
    return result;
  }
  CoordinateMask active_prev = presaturated_;
  double h = std::min(options_.initial_step, options_.max_step);
  double cap = kInf, last_h = 0.0;
  double cost = 0.0;
  std::vector<double> cost_before;  // cost at each sample, for reverting
  cost_before.reserve(samples.capacity());
  cost_before.push_back(0.0);

  JointVector u0, q_new, err;
  auto terminate = [&](TerminationReason reason, std::string message) {
    result.reason = reason;
    result.message = std::move(message);
  };

  for (int step = 0;; ++step) {
    const double remaining = direction_ * (t1 - t);
    if (remaining <= 1e-14) {
      t = t1;
      terminate(TerminationReason::kCompleted, "reached t = " + format("%.6g", t1));
      break;
    }
    if (step >= options_.max_steps) {
      terminate(TerminationReason::kMaxSteps, "stopped after planner.max_steps steps");
      break;
    }
    if (stop.should_stop()) {
      terminate(TerminationReason::kTerminated, "stopped at t = " + format("%.6g", t) + " (time budget or cancel)");
      break;
    }
    h = std::min({h, options_.max_step, cap, remaining});
    if (remaining - h < 1e-12) h = remaining;
    if (h < options_.min_step) {
      terminate(TerminationReason::kStepUnderflow,
                "no step above planner.min_step keeps the error within tolerance at t = " + format("%.6g", t));
      break;
    }

    const SnsResult sns = admissible_velocity(t, q, h, u0);
    if (sns.status != SnsStatus::kFeasible) {
      if (h > options_.event_tolerance) {
        cap = h / 2, h = cap;
        continue;
      }
      terminate(TerminationReason::kNoAdmissibleVelocity,
                "no admissible velocity advances the task at t = " + format("%.6g", t) + " (rank(J S) < m)");
      break;
    }
    samples.back().cost_rate = 0.5 * u0.dot(W_ * u0);  // G_inst at the sample (2.4)
    const CoordinateMask sat = sns.saturated;
    const CoordinateMask added = sat & ~active_prev, released = active_prev & ~sat;
    if (released && last_h > options_.event_tolerance && samples.size() > 1) {
      // The release happened during the last step: go back and take it in smaller pieces.
      samples.pop_back();
      cost_before.pop_back();
      t = samples.back().t;
      q = samples.back().q;
      cost = cost_before.back();
      active_prev = samples.back().saturated;
      cap = last_h / 2, h = cap;
      last_h = samples.size() > 1 ? direction_ * (samples.back().t - samples[samples.size() - 2].t) : 0.0;
      ++result.rejected_steps;
      continue;
    }
    if (added && h > options_.event_tolerance) {
      cap = h / 2, h = cap;
      ++result.rejected_steps;
      continue;
    }
    // fixed velocities of the saturated coordinates (in tau)
    JointVector fixed = direction_ * u0;
    for (int i = 0; i < n; ++i)
      if (!in_mask(sat, i)) fixed[i] = 0.0;

    // Dormand-Prince 5(4) step in tau, the saturated coordinates moving at `fixed`.
    double dcost = 0.0;
    const bool ok = stepper_.step(
        0.0, q, h,
        [&](double s, const JointVector& y, JointVector& u, double& rate) {
          return velocity(t + direction_ * s, y, sat, fixed, u, rate);
        },
        q_new, err, dcost);
    if (!ok) {
      h /= 2;
      ++result.rejected_steps;
      continue;
    }
    const double err_norm =
        Stepper::error_norm(q, q_new, err, options_.relative_tolerance, options_.absolute_tolerance);
    if (!(err_norm <= 1.0)) {
      h *= Stepper::step_factor(err_norm);
      ++result.rejected_steps;
      continue;
    }
    const double t_new = t + direction_ * h;
    // Saturated coordinates land exactly on their limits.
    for (int i = 0; i < n; ++i) {
      if (!in_mask(sat, i)) continue;
      if (std::abs(q_new[i] - lower_limit_[i]) < 1e-9) q_new[i] = lower_limit_[i];
      if (std::abs(q_new[i] - upper_limit_[i]) < 1e-9) q_new[i] = upper_limit_[i];
    }
    if (!correct(t_new, q_new, sat)) {
      h /= 2;
      ++result.rejected_steps;
      continue;
    }
    // A free coordinate crossing its limit within the step: shorten the step to meet the limit.
    bool crossed = false;
    for (int i = 0; i < n; ++i)
      if (!in_mask(sat, i) && (q_new[i] < lower_limit_[i] - 1e-12 || q_new[i] > upper_limit_[i] + 1e-12)) crossed = true;
    if (crossed) {
      cap = h / 2, h = cap;
      ++result.rejected_steps;
      if (h < options_.min_step) {
        terminate(TerminationReason::kStepUnderflow, "a limit cannot be met at t = " + format("%.6g", t));
        break;
      }
      continue;
    }

    // Accept.
    for (int i = 0; i < n; ++i)
      if (released & (1u << i))
        result.events.push_back({t, LimitEvent::Kind::kRelease, i, std::abs(q[i] - upper_limit_[i]) < 1e-9});
    for (int i = 0; i < n; ++i)
      if (added & (1u << i))
        result.events.push_back({t_new, LimitEvent::Kind::kSaturate, i, std::abs(q_new[i] - upper_limit_[i]) < 1e-9});
    if (added || released) cap = kInf;
    t = t_new;
    q = q_new;
    cost += dcost;
    samples.push_back(make_sample(t, q, sat));
    cost_before.push_back(cost);
    ++result.accepted_steps;
    last_h = h;
    active_prev = sat;
    if (samples.back().condition > options_.max_condition) {
      terminate(TerminationReason::kSingular, "cond(J) = " + format("%.3g", samples.back().condition) +
                                                  " exceeds planner.max_condition at t = " + format("%.6g", t));
      break;
    }
    h *= Stepper::step_factor(err_norm);
  }
  result.t_end = t;
  result.cost = cost;
  if (samples.size() > 1) {  // G_inst at the last sample, from the velocity there when it has one
    const SnsResult last = admissible_velocity(t, q, options_.event_tolerance, u0);
    samples.back().cost_rate =
        last.status == SnsStatus::kFeasible ? 0.5 * u0.dot(W_ * u0) : samples[samples.size() - 2].cost_rate;
  }
  return result;
}

}  // namespace bb::instant
