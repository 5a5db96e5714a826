#include "instant/bidirectional_planner.hpp"

#include "rikc/actuator_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "rikc/forward_map.hpp"
#include "rikc/jacobian_singular_values.hpp"

namespace bb::instant {
namespace {
// s(tau): 0 -> 1 with zero slopes at both ends
double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}
std::string format(const char* fmt, double a, double b = 0.0) {
  char buf[200];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}
}  // namespace

void BidirectionalOptions::validate() const {
  for (auto [v, key] : {std::pair{max_step, "max_step"}, {initial_step, "initial_step"}, {min_step, "min_step"},
                        {relative_tolerance, "relative_tolerance"}, {absolute_tolerance, "absolute_tolerance"},
                        {newton_tolerance, "newton_tolerance"}, {meet_tolerance, "meet_tolerance"},
                        {end_fraction, "end_fraction"}})
    if (!(v > 0.0) || !std::isfinite(v))
      throw InvalidInput(std::string("connect.") + key + ": expected a positive number, got " + std::to_string(v));
  if (!(end_fraction < 0.1)) throw InvalidInput("connect.end_fraction: expected a small fraction below 0.1");
}

BidirectionalPlanner::BidirectionalPlanner(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                                           BidirectionalOptions options)
    : chain_(chain), task_(task), options_(options) {
  options_.validate();
  rikc::check_compatible(chain_, task_.space());
}

bool BidirectionalPlanner::half_velocity(double t, const JointVector& q, double sign, const JointVector& preferred,
                                         JointVector& u, double& rate) {
  if (!rikc::in_actuator_domain(chain_, q)) return false;  // a trial point past q_c = 0: no W there
  rikc::forward_map(chain_, task_.space(), q, x_, &J_);
  rikc::weighting_matrix(chain_, options_.criterion, q, W_);
  task_.evaluate(t, xt_, &xdot_);
  xdot_ *= sign;
  const auto info = pinv_.factor(J_, W_);
  if (!info.positive_definite_weight || info.rank < J_.rows()) return false;
  pinv_.solve_about(xdot_, preferred, u);  // J^# xdot + P qdot_N  (3.8)
  rate = 0.5 * u.dot(W_ * u);
  return std::isfinite(rate);
}

bool BidirectionalPlanner::correct(double t, JointVector& q) {
  task_.evaluate(t, xt_, nullptr);
  JointVector delta;
  for (int it = 0;; ++it) {
    rikc::forward_map(chain_, task_.space(), q, x_, &J_);
    rikc::task_difference(task_.space(), x_, xt_, e_);
    if (e_.lpNorm<Eigen::Infinity>() <= options_.newton_tolerance) return true;
    if (it == options_.max_newton_iterations) return e_.norm() <= 1e-10;
    if (!rikc::in_actuator_domain(chain_, q)) return false;  // a Newton iterate past q_c = 0
    rikc::weighting_matrix(chain_, options_.criterion, q, W_);
    const auto info = pinv_.factor(J_, W_);
    if (!info.positive_definite_weight || info.rank < J_.rows()) return false;
    e_ = -e_;
    pinv_.solve(e_, delta);
    q += delta;
  }
}

double BidirectionalPlanner::task_error(double t, const JointVector& q) {
  task_.evaluate(t, xt_, nullptr);
  rikc::forward_map(chain_, task_.space(), q, x_, nullptr);
  rikc::task_difference(task_.space(), x_, xt_, e_);
  return e_.norm();
}

PathSample BidirectionalPlanner::sample(double t, const JointVector& q, double rate) {
  PathSample s;
  s.t = t;
  s.q = q;
  rikc::actuator_map(chain_, q, s.phi);
  rikc::forward_map(chain_, task_.space(), q, x_, &J_);
  const double relative_singular = rikc::relative_smallest_singular_value(J_);
  s.condition = relative_singular > 0.0 ? 1.0 / relative_singular : 1e300;
  s.cost_rate = rate;
  return s;
}

const char* to_string(ConnectStatus status) {
  switch (status) {
    case ConnectStatus::kMet: return "met";
    case ConnectStatus::kMissed: return "missed";
    case ConnectStatus::kLeftLimits: return "left limits";
    case ConnectStatus::kStepFailed: return "step failed";
    case ConnectStatus::kMaxSteps: return "max steps";
    case ConnectStatus::kEndOffTask: return "end off task";
    case ConnectStatus::kEndSingular: return "end singular";
    case ConnectStatus::kTerminated: return "terminated";
  }
  return "?";
}

BidirectionalResult BidirectionalPlanner::connect(double t_A, const JointVector& q_A, double t_B, const JointVector& q_B,
                                                  const TerminationCondition& stop) {
  const int n = chain_.joint_coordinates();
  if (!(t_A < t_B) || t_A < 0.0 || t_B > 1.0)
    throw InvalidInput("connect: expected 0 <= t_A < t_B <= 1, got t_A = " + format("%.6g", t_A) + ", t_B = " + format("%.6g", t_B));
  for (const auto* q : {&q_A, &q_B})
    if (q->size() != n) throw InvalidInput("connect: expected configurations of " + std::to_string(n) + " coordinates");
  JointVector a = q_A, b = q_B;
  BidirectionalResult result;
  for (auto [q, t, name] : {std::tuple{&a, t_A, "start"}, std::tuple{&b, t_B, "end"}}) {
    const double e = task_error(t, *q);
    if (!(e <= 1e-6)) {
      result.status = ConnectStatus::kEndOffTask;
      result.message = std::string("connect: the ") + name + " configuration misses the task at t = " + format("%.6g", t) +
                       " by " + format("%.3g", e) + " (more than 1e-6)";
      return result;
    }
    if (!correct(t, *q)) {
      result.status = ConnectStatus::kEndSingular;
      result.message = std::string("connect: the ") + name + " configuration is singular";
      return result;
    }
  }
  const double T = t_B - t_A, half = 0.5 * T, tau_end = half * (1.0 - options_.end_fraction);
  result.t_meet = t_A + half;
  std::vector<PathSample> forward, backward;
  JointVector ua, ub, pref;
  double ra = 0.0, rb = 0.0;
  // the derivative at the start of the next step where both halves have it: the step's first stage
  // (the same arithmetic as the right-hand side's at (tau, y), so the same numbers)
  bool have_first = half_velocity(t_A, a, 1.0, JointVector::Zero(n), ua, ra);
  have_first = half_velocity(t_B, b, -1.0, JointVector::Zero(n), ub, rb) && have_first;
  forward.push_back(sample(t_A, a, ra));
  backward.push_back(sample(t_B, b, rb));

  // the coupled right-hand side (3.9) on y = [q_a; q_b]
  auto rhs = [&](double tau, const Pair& y, Pair& dy, double& rate) {
    const JointVector qa = y.head(n), qb = y.tail(n);
    const double s = smoothstep(tau / half);
    pref = (s / (T - 2.0 * tau)) * (qb - qa);  // s(tau) qdot_N  (3.10)
    JointVector da, db;
    double r1, r2;
    if (!half_velocity(t_A + tau, qa, 1.0, pref, da, r1)) return false;
    pref = -pref;
    if (!half_velocity(t_B - tau, qb, -1.0, pref, db, r2)) return false;
    dy.resize(2 * n);
    dy.head(n) = da;
    dy.tail(n) = db;
    rate = r1 + r2;
    return true;
  };
  Pair y(2 * n), y_new, err, first(2 * n);
  y.head(n) = a;
  y.tail(n) = b;
  double first_rate = ra + rb;
  first.head(n) = ua;
  first.tail(n) = ub;
  double tau = 0.0, h = options_.initial_step, cost = 0.0;
  DormandPrince<Pair>::Controller controller;
  for (int step = 0; tau < tau_end; ++step) {
    if (step >= options_.max_steps) {
      result.status = ConnectStatus::kMaxSteps;
      result.message = "stopped after connect.max_steps steps";
      break;
    }
    if (stop.should_stop()) {
      result.status = ConnectStatus::kTerminated;
      result.message = "stopped by the termination condition at tau = " + format("%.6g", tau);
      break;
    }
    if (tau_end - tau < options_.min_step) break;  // (there to a rounding: the last stretch below covers it)
    // a step covers at most half of what is left to the middle time, where the steering's rate
    // 1 / (T - 2 tau) is unbounded: a longer one puts its last stages next to that pole
    h = std::min({h, options_.max_step, tau_end - tau, 0.5 * (half - tau)});
    if (h < options_.min_step) {
      result.status = ConnectStatus::kStepFailed;
      result.message = "no step above the minimum keeps the error within tolerance at tau = " + format("%.6g", tau);
      break;
    }
    double dcost = 0.0;
    if (!stepper_.step(tau, y, h, rhs, y_new, err, dcost, have_first ? &first : nullptr, first_rate)) {
      h *= 0.5;
      continue;
    }
    const double en = DormandPrince<Pair>::error_norm(y, y_new, err, options_.relative_tolerance, options_.absolute_tolerance);
    if (!(en <= 1.0)) {
      h *= controller.rejected(en);
      continue;
    }
    JointVector qa = y_new.head(n), qb = y_new.tail(n);
    if (!correct(t_A + tau + h, qa) || !correct(t_B - tau - h, qb)) {
      h *= 0.5;
      continue;
    }
    if (!rikc::in_actuator_domain(chain_, qa) || !rikc::in_actuator_domain(chain_, qb)) {
      // on the task past q_c = 0 (the compliance synthesis allows it; the actuator map does not)
      result.status = ConnectStatus::kLeftLimits;
      result.message = "a half left the actuator map's domain (a compliance <= 0) at tau = " + format("%.6g", tau + h);
      tau = tau_end + 1.0;  // stop, as at a limit
      break;
    }
    tau = h == tau_end - tau ? tau_end : tau + h;  // (the last step lands on tau_end, not a rounding short of it)
    y.head(n) = qa;
    y.tail(n) = qb;
    cost += dcost;
    double r1 = 0.0, r2 = 0.0;
    const double s = smoothstep(tau / half);
    pref = (s / (T - 2.0 * tau)) * (qb - qa);
    have_first = half_velocity(t_A + tau, qa, 1.0, pref, ua, r1);
    pref = -pref;
    have_first = half_velocity(t_B - tau, qb, -1.0, pref, ub, r2) && have_first;
    first.head(n) = ua;
    first.tail(n) = ub;
    first_rate = r1 + r2;
    forward.push_back(sample(t_A + tau, qa, r1));
    backward.push_back(sample(t_B - tau, qb, r2));
    for (int i = 0; i < n; ++i)
      for (const auto* q : {&qa, &qb})
        if ((*q)[i] < chain_.lower_limit(i) || (*q)[i] > chain_.upper_limit(i)) {
          result.status = ConnectStatus::kLeftLimits;
          result.message = "a half left the limits of " + chain_.coordinate_name(i) + " at tau = " + format("%.6g", tau);
          tau = tau_end + 1.0;  // stop
        }
    h *= controller.accepted(en);
  }
  // the last fraction to the middle time by one Euler step with the velocities at tau, steering
  // included: the steering makes the middle a removable singularity of the joined path (the gap
  // closes as T - 2 tau), so each half covers half of the gap in its null space and the other
  // half's task motion in its range, and they meet up to the second order in the step
  JointVector qa = y.head(n), qb = y.tail(n);
  if (tau <= tau_end + 0.5) {
    double r;
    const double rest = half - tau;
    if (have_first) {
      qa += rest * ua;
      qb += rest * ub;
    } else {  // (a half without a velocity at tau: each follows the task alone)
      if (half_velocity(t_A + tau, qa, 1.0, JointVector::Zero(n), ua, r)) qa += rest * ua;
      if (half_velocity(t_B - tau, qb, -1.0, JointVector::Zero(n), ub, r)) qb += rest * ub;
    }
    correct(result.t_meet, qa);
    correct(result.t_meet, qb);
    if (!rikc::in_actuator_domain(chain_, qa)) qa = forward.back().q;  // (the last sample's, then: the halves miss)
    if (!rikc::in_actuator_domain(chain_, qb)) qb = backward.back().q;
    forward.back() = sample(result.t_meet, qa, forward.back().cost_rate);
    backward.back() = sample(result.t_meet, qb, backward.back().cost_rate);
  }
  result.gap = (qb - qa).norm();
  result.met = result.message.empty() && result.gap <= options_.meet_tolerance;
  if (result.message.empty()) result.status = result.met ? ConnectStatus::kMet : ConnectStatus::kMissed;
  if (result.message.empty())
    result.message = result.met ? "the halves met at t = " + format("%.6g", result.t_meet)
                                : "the halves missed each other by " + format("%.3g", result.gap) + " at t = " +
                                      format("%.6g", result.t_meet);
  result.cost = cost;
  result.samples = std::move(forward);
  for (size_t i = backward.size() - 1; i-- > 0;) result.samples.push_back(backward[i]);  // (3.11)
  for (const auto& s : result.samples) result.max_task_error = std::max(result.max_task_error, task_error(s.t, s.q));
  return result;
}

BidirectionalResult BidirectionalPlanner::connect_via(double t_A, const JointVector& q_A, double t_via,
                                                      const JointVector& q_via, double t_B, const JointVector& q_B) {
  BidirectionalResult first = connect(t_A, q_A, t_via, q_via);
  BidirectionalResult second = connect(t_via, q_via, t_B, q_B);
  BidirectionalResult out;
  out.met = first.met && second.met;
  out.status = !first.met ? first.status : second.status;
  out.gap = std::max(first.gap, second.gap);
  out.t_meet = first.t_meet;
  out.cost = first.cost + second.cost;
  out.max_task_error = std::max(first.max_task_error, second.max_task_error);
  out.samples = std::move(first.samples);
  out.samples.insert(out.samples.end(), second.samples.begin() + 1, second.samples.end());
  out.message = "via t = " + format("%.6g", t_via) + ": " + first.message + "; " + second.message;
  return out;
}

}  // namespace bb::instant
