#include "deform/path_deformer.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <optional>

#include "deform/nlopt_deformation.hpp"
#include "instant/sample_interpolation.hpp"
#include "instant/start_projection.hpp"
#include "rikc/forward_map.hpp"
#include "rikc/jacobian_singular_values.hpp"
#include "selfmotion/self_motion_tracer.hpp"

namespace bb::deform {
namespace {

instant::StartProjection on_task(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task, double t,
                                 const JointVector& guess) {
  TaskVector x;
  task.evaluate(t, x);
  instant::ProjectionOptions p;
  p.tolerance = 1.0;
  p.subject = "the path";
  return instant::project_onto_task_point(chain, task.space(), x, guess, p, "t = " + std::to_string(t));
}

// A guess projected onto x(t) with the coordinates it would push past a limit held there: Newton
// steps (least squares) in the other coordinates, a coordinate that crosses its limit on the way
// held from then on. Where the optimum runs along a limit (a compliance at 0.001) the plain
// projection of a refined node lands just past it; this lands on the limit. Not ok() when it does
// not converge to 1e-12 within 30 steps or moves farther than 1 from the guess.
instant::StartProjection on_task_holding_limits(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                                                double t, const JointVector& guess) {
  instant::StartProjection out;
  out.status = instant::ProjectionStatus::kNotConverged;
  out.message = "the projection holding its limits did not converge at t = " + std::to_string(t);
  const int n = chain.joint_coordinates();
  TaskVector x, f, e;
  task.evaluate(t, x);
  TaskJacobian J;
  JointVector q = guess;
  std::vector<bool> held(static_cast<size_t>(n), false);
  for (int i = 0; i < n; ++i)
    if (q[i] <= chain.lower_limit(i) || q[i] >= chain.upper_limit(i)) {
      q[i] = std::clamp(q[i], chain.lower_limit(i), chain.upper_limit(i));
      held[static_cast<size_t>(i)] = true;
    }
  for (int it = 0; it < 30; ++it) {
    rikc::forward_map(chain, task.space(), q, f, &J);
    rikc::task_difference(task.space(), f, x, e);
    if (e.cwiseAbs().maxCoeff() <= 1e-12) {
      if ((q - guess).norm() > 1.0) return out;
      out.status = instant::ProjectionStatus::kProjected;
      out.message.clear();
      out.q = q;
      out.task_error = e.norm();
      out.iterations = it;
      return out;
    }
    for (int i = 0; i < n; ++i)
      if (held[static_cast<size_t>(i)]) J.col(i).setZero();
    const Eigen::MatrixXd Jd = J;
    const Eigen::VectorXd dq = Jd.completeOrthogonalDecomposition().solve(-Eigen::VectorXd(e));
    for (int i = 0; i < n; ++i) {
      q[i] += dq[i];
      if (q[i] < chain.lower_limit(i) || q[i] > chain.upper_limit(i)) {
        q[i] = std::clamp(q[i], chain.lower_limit(i), chain.upper_limit(i));
        held[static_cast<size_t>(i)] = true;
      }
    }
  }
  return out;
}

// The same from the first of several guesses that projects within the limits: the guess clamped
// into the limits (a spline between nodes on a limit dips past it by rounding), then the others
// (configurations of the path next to t, feasible, on the same self-motion path where the
// feasible set is too thin for a spline between them). The first failure's message stands.
instant::StartProjection on_task_from(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task, double t,
                                      const JointVector& guess, std::initializer_list<const JointVector*> others) {
  JointVector clamped = guess;
  for (int i = 0; i < chain.joint_coordinates(); ++i) clamped[i] = std::clamp(clamped[i], chain.lower_limit(i), chain.upper_limit(i));
  auto first = on_task(chain, task, t, clamped);
  if (first.ok()) return first;
  for (const JointVector* q : others) {
    auto p = on_task(chain, task, t, *q);
    if (p.ok()) return p;
  }
  // (a node on a limit whose projection leaves it by a little: held on the limit)
  if (auto p = on_task_holding_limits(chain, task, t, clamped); p.ok()) return p;
  for (const JointVector* q : others)
    if (auto p = on_task_holding_limits(chain, task, t, *q); p.ok()) return p;
  return first;
}

}  // namespace

const char* to_string(DeformStatus status) {
  switch (status) {
    case DeformStatus::kConverged: return "converged";
    case DeformStatus::kNotConverged: return "not_converged";
    case DeformStatus::kNodeOffTask: return "node_off_task";
    case DeformStatus::kNodeSingular: return "node_singular";
    case DeformStatus::kTerminated: return "terminated";
  }
  return "?";
}

const char* to_string(Optimizer optimizer) {
  switch (optimizer) {
    case Optimizer::kIpopt: return "ipopt";
    case Optimizer::kNloptLbfgs: return "nlopt_lbfgs";
    case Optimizer::kNloptSlsqp: return "nlopt_slsqp";
  }
  return "?";
}

void DeformOptions::validate() const {
  if (nodes < 3) throw InvalidInput("deform.nodes: expected at least 3, got " + std::to_string(nodes));
  if (!(arc_half_width > 0.0)) throw InvalidInput("deform.arc_half_width: expected a positive arc length");
  if (!(recentre_within >= 0.0) || !std::isfinite(recentre_within))
    throw InvalidInput("deform.recentre_within: expected an arc length of 0 or more, got " + std::to_string(recentre_within));
  if (!(task_error_threshold > 0.0)) throw InvalidInput("deform.task_error_threshold: expected a positive number");
  if (max_refinements < 0) throw InvalidInput("deform.max_refinements: expected 0 or more, got " + std::to_string(max_refinements));
  if (max_recentrings < 0) throw InvalidInput("deform.max_recentrings: expected 0 or more, got " + std::to_string(max_recentrings));
  if (!(ipopt.tolerance > 0.0 && ipopt.tolerance < 1.0))
    throw InvalidInput("deform.tolerance: expected a number in (0, 1), got " + std::to_string(ipopt.tolerance));
  if (ipopt.crawl_iterations < 1)
    throw InvalidInput("deform.crawl_iterations: expected at least 1 iteration, got " + std::to_string(ipopt.crawl_iterations));
  if (ipopt.max_iterations < 0)  // 0: Ipopt evaluates the start only (its derivative checker)
    throw InvalidInput("deform.max_iterations: expected 0 or more, got " + std::to_string(ipopt.max_iterations));
  for (const double t : required_times)  // checked here, so that every command refuses them alike
    if (!(t > 0.0 && t < 1.0)) throw InvalidInput("deform.required_times: " + std::to_string(t) + " is not inside (0, 1)");
}

PathNodes discretise_initial_path(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                                  const std::vector<instant::PathSample>& initial, int nodes,
                                  const std::vector<double>& required_times) {
  if (nodes < 3) throw InvalidInput("deform.nodes: expected at least 3, got " + std::to_string(nodes));
  if (initial.size() < 2) throw InvalidInput("deform: the initial path needs at least 2 samples");
  if (std::abs(initial.front().t) > 1e-9 || std::abs(initial.back().t - 1.0) > 1e-9)
    throw InvalidInput("deform: the initial path must run from t = 0 to t = 1, it runs from " + std::to_string(initial.front().t) + " to " + std::to_string(initial.back().t));
  PathNodes out;
  out.times.resize(static_cast<size_t>(nodes));
  for (int i = 0; i < nodes; ++i) out.times[static_cast<size_t>(i)] = static_cast<double>(i) / (nodes - 1);
  for (const double t : required_times) {  // a required time replaces the nearest uniform one
    if (!(t > 0.0 && t < 1.0)) throw InvalidInput("deform.required_times: " + std::to_string(t) + " is not inside (0, 1)");
    size_t nearest = 1;
    for (size_t i = 1; i + 1 < out.times.size(); ++i)
      if (std::abs(out.times[i] - t) < std::abs(out.times[nearest] - t)) nearest = i;
    out.times[nearest] = t;
  }
  std::sort(out.times.begin(), out.times.end());
  if (std::adjacent_find(out.times.begin(), out.times.end(), [](double a, double b) { return b - a < 1e-9; }) !=
      out.times.end())
    throw InvalidInput("deform.required_times: two required times share a node; use more nodes");
  return discretise_initial_path_at(chain, task, initial, std::move(out.times));
}

PathNodes discretise_initial_path_at(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                                     const std::vector<instant::PathSample>& initial, std::vector<double> times) {
  const int nodes = static_cast<int>(times.size());
  if (nodes < 3 || times.front() != 0.0 || times.back() != 1.0 ||
      std::adjacent_find(times.begin(), times.end(), [](double a, double b) { return b - a < 1e-9; }) != times.end())
    throw InvalidInput("deform.node_times: expected at least 3 increasing times from 0 to 1");
  PathNodes out;
  out.times = std::move(times);
  out.configurations.resize(nodes, chain.joint_coordinates());
  for (int i = 0; i < nodes; ++i) {
    const double t = out.times[static_cast<size_t>(i)];
    if (i == 0 || i == nodes - 1) {
      out.configurations.row(i) = (i == 0 ? initial.front().q : initial.back().q).transpose();
      continue;
    }
    // (guesses: the initial path's samples around t where its interpolation does not project)
    const auto after = std::lower_bound(initial.begin(), initial.end(), t, [](const auto& s, double v) { return s.t < v; });
    const JointVector& q_after = (after == initial.end() ? initial.back() : *after).q;
    const JointVector& q_before = (after == initial.begin() ? initial.front() : *(after - 1)).q;
    const auto p = on_task_from(chain, task, t, instant::interpolate(initial, t), {&q_before, &q_after});
    if (!p.ok()) {
      out.projected = false;
      out.message = "deform: node " + std::to_string(i) + " at t = " + std::to_string(t) + ": " + p.message;
      return out;
    }
    out.configurations.row(i) = p.q.transpose();
  }
  return out;
}

DeformOutcome deform_path(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                          const std::vector<instant::PathSample>& initial, const DeformOptions& options,
                          const TerminationCondition& stop) {
  options.validate();
  const auto t_start = std::chrono::steady_clock::now();
  if (initial.size() < 2) throw InvalidInput("deform: the initial path needs at least 2 samples");
  if (std::abs(initial.front().t) > 1e-9 || std::abs(initial.back().t - 1.0) > 1e-9)
    throw InvalidInput("deform: the initial path must run from t = 0 to t = 1, it runs from " + std::to_string(initial.front().t) + " to " + std::to_string(initial.back().t));
  const int n = chain.joint_coordinates(), np = chain.kinematic_joints();
  const bool periodic = options.boundary == PathBoundary::kPeriodic;
  Eigen::VectorXd shift = Eigen::VectorXd::Zero(n);
  if (periodic) {  // q(1) = q(0) + whole turns of the angles; everything else must return
    const JointVector d = initial.back().q - initial.front().q;
    for (int i = 0; i < n; ++i) {
      shift[i] = i < np ? 2 * std::numbers::pi * std::round(d[i] / (2 * std::numbers::pi)) : 0.0;
      if (std::abs(d[i] - shift[i]) > 1e-6)
        throw InvalidInput("deform: periodic ends need a cyclic initial path, but " + chain.coordinate_name(i) +
                           " ends " + std::to_string(d[i] - shift[i]) + " from where it started");
    }
  }
  selfmotion::TraceOptions trace;
  trace.criterion = options.criterion;
  trace.max_arc_length = options.arc_half_width;
  selfmotion::SelfMotionTracer tracer(chain, task.space(), trace);

  DeformOutcome out;
  PathNodes discretised = options.node_times.empty()
                              ? discretise_initial_path(chain, task, initial, options.nodes, options.required_times)
                              : discretise_initial_path_at(chain, task, initial, options.node_times);
  if (!discretised.projected) {
    out.status = DeformStatus::kNodeOffTask;
    out.message = discretised.message;
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    return out;
  }
  std::vector<double> times = std::move(discretised.times);
  int k = static_cast<int>(times.size());
  std::vector<JointVector> node_q;
  for (int i = 0; i < k; ++i) node_q.push_back(discretised.configurations.row(i).transpose());
  // A node's path of the last round and the arc length on it its configuration has now (a node
  // of the first round, or a node a refinement adds, has none): a re-centred path is the last one
  // cut and extended (SelfMotionTracer::recentre), not traced again.
  std::vector<std::optional<selfmotion::SelfMotionPath>> last_path(static_cast<size_t>(k));
  std::vector<double> last_psi(static_cast<size_t>(k), 0.0);
  // a node whose path is a whole component from the atlas: re-based in later rounds, not re-centred
  // (1); or a piece +-s of one, re-centred by cutting the piece anew (2)
  constexpr char kWhole = 1, kPiece = 2;
  std::vector<char> from_atlas(static_cast<size_t>(k), 0);
  // (a component whose trace failed or ran out of arc length at an end is no whole one: a node on
  // it is traced +-s, whose own trace may locate the singularity that stopped the other)
  auto is_whole = [](const selfmotion::SelfMotionPath& p) {
    auto whole_end = [](const selfmotion::SelfMotionStop& end) {
      return end.reason == selfmotion::StopReason::kClosed || end.reason == selfmotion::StopReason::kLimit ||
             end.reason == selfmotion::StopReason::kSingularity;
    };
    return whole_end(p.lower_stop()) && whole_end(p.upper_stop());
  };
  bool first = true;
  for (int round = 0;; ++round) {
    const int m = periodic ? k - 1 : k;
    std::vector<selfmotion::SelfMotionPath> paths;
    for (int i = 0; i < m; ++i) {
      TaskVector x;
      task.evaluate(times[static_cast<size_t>(i)], x);
      const auto& last = last_path[static_cast<size_t>(i)];
      double centre = last_psi[static_cast<size_t>(i)];
      if (last && !last->closed()) centre = std::clamp(centre, last->lower_bound(), last->upper_bound());  // (an optimiser's bound relaxation)
      selfmotion::TraceOutcome traced;
      if (last && std::isfinite(centre)) {
        if (from_atlas[static_cast<size_t>(i)] == kWhole) traced.path = last->rebased(centre);
        else if (from_atlas[static_cast<size_t>(i)] == kPiece) traced.path = last->around(centre, options.arc_half_width);
        else traced = tracer.recentre(x, *last, centre);
      } else {
        if (options.atlas)
          if (auto p = options.atlas->path_through(x, node_q[static_cast<size_t>(i)]); p && is_whole(*p)) {
            traced.path = options.atlas_whole ? std::move(*p) : p->around(0.0, options.arc_half_width);
            from_atlas[static_cast<size_t>(i)] = options.atlas_whole ? kWhole : kPiece;
          }
        if (!traced.path) traced = tracer.try_trace(x, node_q[static_cast<size_t>(i)]);
      }
      if (!traced.path) {  // (in a later round: the earlier round's result is void)
        out.status = DeformStatus::kNodeSingular;
        out.converged = false;
        out.stayed_in_class = false;
        out.message = "deform: node " + std::to_string(i) + " at t = " + std::to_string(times[static_cast<size_t>(i)]) +
                      ": " + traced.message;
        out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
        return out;
      }
      paths.push_back(std::move(*traced.path));
    }
    const ReducedDeformation problem(chain, options.criterion, times, std::move(paths), options.boundary, shift,
                                     options.compliance_spline);
    if (first) out.cost_initial = problem.cost(problem.initial());
    first = false;
    IpoptOptions ipopt = options.ipopt;
    // a round stops early only where another re-centring follows and one more is left after it, so
    // that the last re-centring allowed follows a converged round
    if (out.recentrings + 1 < options.max_recentrings) ipopt.arc_stop_distance = std::min(options.recentre_within, 0.5 * options.arc_half_width);
    const DeformationResult r =
        options.optimizer == Optimizer::kIpopt ? deform_with_ipopt(problem, ipopt, stop)
                                               : deform_with_nlopt(problem, options.optimizer, 1e-12, 20000, stop);
    out.iterations += r.iterations;
    out.dense_after_sparse += r.dense_after_sparse ? 1 : 0;
    out.optimizer_seconds += r.seconds;
    out.converged = r.converged;
    const bool stopped = r.terminated || stop.should_stop();  // no re-centring or refinement after this round
    out.status = r.converged                                     ? DeformStatus::kConverged
                 : r.terminated || (r.stopped_at_arc_bound && stopped) ? DeformStatus::kTerminated
                                                               : DeformStatus::kNotConverged;
    out.optimizer_status = r.status;
    out.cost = r.cost;
    const Eigen::MatrixXd Y = problem.nodes(r.u);
    for (int i = 0; i < m; ++i) {
      node_q[static_cast<size_t>(i)] = Y.row(i).transpose();
      last_psi[static_cast<size_t>(i)] = problem.psi_of(i, r.u);
    }
    if (periodic) node_q[static_cast<size_t>(k - 1)] = node_q[0] + shift;
    // re-centre where the optimum touches a prescribed bound +-s (not a limit or bifurcation)
    bool touched_s = false;
    bool at_bifurcation = false;
    out.nodes_at_bound.clear();
    for (int v : r.at_bound) {
      const int i = problem.node_of_variable(v);
      const auto& p = problem.node_path(i);
      const bool upper = std::abs(r.u[v] - p.upper_bound()) < std::abs(r.u[v] - p.lower_bound());
      const auto& bound = upper ? p.upper_stop() : p.lower_stop();
      if (bound.reason == selfmotion::StopReason::kMaxArcLength) {
        touched_s = true;
      } else {
        out.nodes_at_bound.push_back(times[static_cast<size_t>(i)]);
        // a re-trace must not start on the bound itself (a singular configuration has no unique
        // tangent): keep the node a hair inside its path
        const double inside = 1e-6 * p.length();
        last_psi[static_cast<size_t>(i)] = upper ? r.u[v] - inside : r.u[v] + inside;
        node_q[static_cast<size_t>(i)] = p.configuration(last_psi[static_cast<size_t>(i)]);
      }
      if (bound.reason == selfmotion::StopReason::kSingularity) at_bifurcation = true;
    }
    if (touched_s && out.recentrings < options.max_recentrings && !stopped) {
      ++out.recentrings;
      for (int i = 0; i < m; ++i) last_path[static_cast<size_t>(i)] = problem.node_path(i);
      continue;
    }
    // the task error (3.14) on a mesh 20 times denser than the nodes
    const int mesh = 20 * (k - 1);
    out.path.clear();
    out.task_error = 0.0;
    out.max_task_error = 0.0;
    out.max_limit_violation = 0.0;
    out.min_relative_singular = 1e300;
    const Eigen::MatrixXd S = problem.coordinates().to_spline(Y);  // the values the spline interpolates
    const Eigen::MatrixXd M = problem.spline().second_derivatives(S, shift);  // the spline's local form: O(k)
    Eigen::VectorXd qv(n), qdv(n);
    double prev_e2 = 0.0;
    bool outside_domain = false;
    double t_outside = 0.0;
    for (int j = 0; j <= mesh; ++j) {
      const double t = static_cast<double>(j) / mesh;
      problem.spline().evaluate(S, M, shift, t, qv, &qdv);
      problem.coordinates().to_joint(qv, qdv);
      JointVector q = qv;
      for (int i = 0; i < n; ++i)
        out.max_limit_violation = std::max({out.max_limit_violation, chain.lower_limit(i) - q[i], q[i] - chain.upper_limit(i)});
      // a spline between nodes on a compliance limit can overshoot it past 0, where no actuator
      // map exists: clamped to the limit here (its task error shows), refined, or not converged
      for (int i = np; chain.has_vsa() && i < n; ++i)
        if (!(q[i] > 0.0)) {
          if (!outside_domain) t_outside = t;
          outside_domain = true;
          q[i] = chain.lower_limit(i);
        }
      TaskVector x, f, e;
      task.evaluate(t, x);
      TaskJacobian J;
      rikc::forward_map(chain, task.space(), q, f, &J);
      rikc::task_difference(task.space(), f, x, e);
      const double e2 = e.squaredNorm();
      if (j > 0) out.task_error += 0.5 * (e2 + prev_e2) / mesh;  // (3.14)
      prev_e2 = e2;
      out.max_task_error = std::max(out.max_task_error, std::sqrt(e2));
      const double relative_singular = rikc::relative_smallest_singular_value(J);
      out.min_relative_singular = std::min(out.min_relative_singular, relative_singular);
      instant::PathSample s;
      s.t = t;
      s.q = q;
      rikc::actuator_map(chain, q, s.phi);
      const JointVector qd = qdv;
      JointMatrix W;
      rikc::weighting_matrix(chain, options.criterion, q, W);
      s.cost_rate = 0.5 * qd.dot(W * qd);
      s.condition = relative_singular > 0.0 ? 1.0 / relative_singular : 1e300;  // finite, as the planners' (outputs refuse inf)
      out.path.push_back(s);
    }
    out.stayed_in_class = !at_bifurcation && out.min_relative_singular > 1e-5;
    out.at_singularity = at_bifurcation;
    if ((out.task_error <= options.task_error_threshold && !outside_domain) || out.refinements >= options.max_refinements || stopped) {
      if (stopped && out.status == DeformStatus::kConverged && out.task_error > options.task_error_threshold) {
        out.status = DeformStatus::kTerminated;  // converged, but its task error was never refined below the threshold
        out.converged = false;
      }
      if (outside_domain && out.status == DeformStatus::kConverged) {
        out.status = DeformStatus::kNotConverged;
        out.converged = false;
        out.message = "deform: the path leaves the actuator map's domain (a joint compliance <= 0) between its nodes at t = " +
                      std::to_string(t_outside) + " after " + std::to_string(out.refinements) + " refinements";
      }
      out.nodes = k;
      out.node_configurations.clear();
      for (int i = 0; i < k; ++i) {
        instant::PathSample s;
        s.t = times[static_cast<size_t>(i)];
        s.q = node_q[static_cast<size_t>(i)];
        out.node_configurations.push_back(s);
      }
      break;
    }
    // refine: double the nodes, the new ones from the current spline projected onto the task
    ++out.refinements;
    std::vector<double> t2;
    std::vector<JointVector> q2;
    std::vector<std::optional<selfmotion::SelfMotionPath>> path2;
    std::vector<double> psi2;
    std::vector<char> from_atlas2;
    for (int i = 0; i < k; ++i) {
      t2.push_back(times[static_cast<size_t>(i)]);
      q2.push_back(node_q[static_cast<size_t>(i)]);
      if (i < m) path2.emplace_back(problem.node_path(i));
      else path2.emplace_back();  // (the periodic copy of node 0: not traced)
      psi2.push_back(last_psi[static_cast<size_t>(i)]);
      from_atlas2.push_back(from_atlas[static_cast<size_t>(i)]);
      if (i + 1 == k) break;
      path2.emplace_back();
      psi2.push_back(0.0);
      from_atlas2.push_back(0);
      const double tm = 0.5 * (times[static_cast<size_t>(i)] + times[static_cast<size_t>(i + 1)]);
      problem.spline().evaluate(S, M, shift, tm, qv, &qdv);
      problem.coordinates().to_joint(qv, qdv);
      const JointVector q = qv;
      t2.push_back(tm);
      const auto p = on_task_from(chain, task, tm, q, {&node_q[static_cast<size_t>(i)], &node_q[static_cast<size_t>(i + 1)]});
      if (!p.ok()) {
        out.status = DeformStatus::kNodeOffTask;
        out.converged = false;
        out.stayed_in_class = false;
        out.message = "deform: refining at t = " + std::to_string(tm) + ": " + p.message;
        out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
        return out;
      }
      q2.push_back(p.q);
    }
    times = std::move(t2);
    node_q = std::move(q2);
    last_path = std::move(path2);
    last_psi = std::move(psi2);
    from_atlas = std::move(from_atlas2);
    k = static_cast<int>(times.size());
  }
  if (out.status != DeformStatus::kConverged && out.message.empty())
    out.message = std::string("deform: ") + to_string(out.status) + " (" + out.optimizer_status + ")";
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return out;
}

}  // namespace bb::deform
