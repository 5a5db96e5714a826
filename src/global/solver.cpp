#include "global/solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <numbers>
#include <set>

#include "instant/start_projection.hpp"

#include "global/route_joiner.hpp"
#include "global/route_search.hpp"
#include "global/window_bounds.hpp"

namespace bb::global {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

void SolveOptions::validate() const {
  roadmap.validate();
  subtask.validate();
  deform.validate();
  if (initial_paths_per_class < 1) throw InvalidInput("bb.initial_paths_per_class: expected at least 1");
  if (retry_initial_paths < 0) throw InvalidInput("bb.retry_initial_paths: expected 0 or more");
  if (complete_nodes_per_subtask < 2) throw InvalidInput("bb.complete_nodes_per_subtask: expected at least 2");
  if (!(time_budget > 0.0)) throw InvalidInput("bb.time_budget: expected a positive number of seconds");
  if (max_deformed_classes < 0) throw InvalidInput("bb.max_deformed_classes: expected 0 (no limit) or more");
  if (bound_window < 1) throw InvalidInput("bb.bound_window: expected 1 (the sub-task bounds alone) or more sub-tasks");
}

BoundaryTask boundary_task(const rikc::TaskManipulationPath& task, const roadmap::BifurcationModel& model,
                           const SolveOptions& options) {
  BoundaryTask out{task, options.roadmap, 0.0};
  out.roadmap.criterion = options.deform.criterion;
  const auto boundary = options.deform.boundary;
  if (boundary == deform::PathBoundary::kPeriodic) {
    constexpr double kCycle = 1e-6;  // of x and dx/dt: a closed spline or circle meets it to rounding
    if (const double gap = task.cycle_gap(); gap > kCycle)
      throw InvalidInput("deform.boundary: periodic ends need a cyclic task (x and dx/dt equal at t = 0 and 1), but they differ by " +
                         std::to_string(gap));
    const auto cv = model.coregular_values(task);
    if (cv.empty())
      throw InvalidInput("deform.boundary: periodic ends need a task that crosses a coregular value (the roadmap starts on one)");
    out.shift = cv.front().t;
    out.task = task.shifted(out.shift);
    out.roadmap.closed_on_condition = cv.front().condition;
    return out;
  }
  for (const int end : {0, 1}) {
    if (!deform::holds_end(boundary, end)) continue;
    const auto& q = end == 0 ? options.fixed_start : options.fixed_end;
    if (!q)
      throw InvalidInput(std::string(end == 0 ? "start" : "end") + ": deform.boundary " + deform::to_string(boundary) +
                         " needs the fixed " + (end == 0 ? "start" : "end") + " configuration");
    (end == 0 ? out.roadmap.fixed_start : out.roadmap.fixed_end) = q;
  }
  return out;
}

Samples unshift(const Samples& path, double shift, const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task) {
  if (shift == 0.0 || path.size() < 2) return path;
  const int angles = chain.kinematic_joints();
  JointVector turns = JointVector::Zero(path.front().q.size());  // q(1) - q(0): whole turns of the angles
  for (int i = 0; i < angles; ++i)
    turns[i] = 2 * std::numbers::pi * std::round((path.back().q[i] - path.front().q[i]) / (2 * std::numbers::pi));
  // the seam tau = 1 - shift (t = 0 and 1) as a sample, projected onto the task
  const double seam = 1.0 - shift;
  TaskVector x;
  task.evaluate(0.0, x);
  instant::ProjectionOptions po;
  po.tolerance = 1e-3;
  const JointVector q_near = interpolate(path, seam);
  const auto projected = instant::project_onto_task_point(chain, task.space(), x, q_near, po);
  const JointVector q_seam = projected.ok() ? projected.q : q_near;  // a cycle's samples lie on the task: the interpolation is off it by its error only
  auto moved = [](instant::PathSample smp, double t, const JointVector& q) {
    smp.t = t;
    smp.q = q;
    return smp;
  };
  auto nearest = [&](double tau) {
    return *std::min_element(path.begin(), path.end(),
                             [&](const auto& a, const auto& b) { return std::abs(a.t - tau) < std::abs(b.t - tau); });
  };
  Samples out{moved(nearest(seam), 0.0, q_seam - turns)};
  for (const auto& smp : path)
    if (smp.t > seam + 1e-12) out.push_back(moved(smp, smp.t - seam, smp.q - turns));
  for (const auto& smp : path)
    if (smp.t < seam - 1e-12 && smp.t + shift > out.back().t + 1e-12) out.push_back(moved(smp, smp.t + shift, smp.q));
  out.push_back(moved(nearest(seam), 1.0, q_seam));
  return out;
}

deform::DeformOptions complete_deform_options(const deform::DeformOptions& base, const roadmap::Roadmap& roadmap,
                                              int nodes_per_subtask) {
  deform::DeformOptions d = base;
  d.required_times.clear();
  d.node_times.clear();
  // nodes per sub-task in proportion to its duration (base.nodes over the whole task), at least
  // nodes_per_subtask in each: the coregular times are nodes
  for (const auto& s : roadmap.subtasks) {
    const int n = std::max(nodes_per_subtask, static_cast<int>(std::ceil((s.t1 - s.t0) * (base.nodes - 1))));
    for (int i = 0; i < n; ++i) d.node_times.push_back(s.t0 + (s.t1 - s.t0) * i / n);
  }
  d.node_times.push_back(1.0);
  d.nodes = static_cast<int>(d.node_times.size());
  return d;
}

SolveResult solve(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task_in,
               const roadmap::BifurcationModel& model, const SolveOptions& options) {
  options.validate();
  const auto t_start = Clock::now();
  auto elapsed = [&] { return since(t_start); };
  SolveResult out;
  // Step 1, on the task shifted onto a coregular value for periodic ends
  const BoundaryTask bt = boundary_task(task_in, model, options);
  const rikc::TaskManipulationPath& task = bt.task;
  const bool periodic = options.deform.boundary == deform::PathBoundary::kPeriodic;
  out.time_shift = bt.shift;
  const roadmap::Roadmap roadmap = roadmap::build_roadmap(chain, task, model, bt.roadmap);
  out.homotopy_classes = roadmap.graph->count_classes_by_formula();
  out.homotopy_classes_traversal = roadmap.graph->count_classes_by_traversal();
  GlobalProblem problem(chain, task, model, roadmap, options.deform.criterion);
  out.seconds.roadmap = elapsed();
  const int K = problem.subtasks();
  auto report = [&](const char* step, const std::string& text) {
    if (options.progress) std::fprintf(stderr, "bbplan solve: [%7.1f s] %s: %s\n", elapsed(), step, text.c_str());
  };
  report("step 1", std::to_string(K) + " sub-tasks, " + std::to_string(out.homotopy_classes) + " homotopy classes");

  // Steps 2 and 3
  std::vector<std::vector<SubtaskClassData>> classes(static_cast<size_t>(K));
  for (int k = 0; k < K; ++k) {
    classes[static_cast<size_t>(k)] = seed_subtask(problem, k, options.subtask, out.subtask_stats);
    deform_subtask(problem, k, classes[static_cast<size_t>(k)], options.subtask, options.deform, out.subtask_stats);
    const auto& placement = roadmap.graph->subtasks()[static_cast<size_t>(k)];
    SubtaskReport r{placement.roadmap.label(), problem.subtask(k).t0, problem.subtask(k).t1,
                    static_cast<int>(placement.roadmap.edges.size()), 0, 0, 0, std::numeric_limits<double>::infinity()};
    for (const auto& c : classes[static_cast<size_t>(k)]) {
      ++r.seeded;
      if (!c.optima.empty()) ++r.with_optimum, r.best = std::min(r.best, c.optima.front().cost);
      r.optima += static_cast<int>(c.optima.size());
    }
    if (!std::isfinite(r.best)) r.best = 0.0;
    out.subtasks.push_back(r);
    report("steps 2-3", "sub-task " + std::to_string(k + 1) + "/" + std::to_string(K) + " " + r.label + ": " +
                            std::to_string(r.seeded) + "/" + std::to_string(r.classes) + " classes seeded, " +
                            std::to_string(r.with_optimum) + " with an optimum");
    if (elapsed() > options.time_budget) break;
  }
  out.seconds.seeds = out.subtask_stats.seed_seconds;
  out.seconds.subtask_deformation = out.subtask_stats.deform_seconds;

  // Step 5 (with Step 4 inside): best-first over routes by lower bound
  // the sub-task bound of a class: its cheapest optimum; for a class whose deformations all left
  // it (their infimum lies on its boundary, in the closure of another class of the sub-task) the
  // sub-task's cheapest optimum; else 0 (no bound keeps the certificate valid)
  std::vector<double> cheapest(static_cast<size_t>(K), 0.0);
  for (int k = 0; k < K; ++k) {
    double m = std::numeric_limits<double>::infinity();
    for (const auto& c : classes[static_cast<size_t>(k)])
      if (!c.optima.empty()) m = std::min(m, c.lower_bound());
    if (std::isfinite(m)) cheapest[static_cast<size_t>(k)] = m;
  }
  auto weight = [&](const RoadmapEdge& e) {
    const int k = roadmap.graph->graph()[e].subtask;
    for (const auto& c : classes[static_cast<size_t>(k)])
      if (c.edge == e) return !c.optima.empty() ? c.lower_bound() : c.left ? cheapest[static_cast<size_t>(k)] : 0.0;
    return 0.0;
  };
  RouteQueue queue(*roadmap.graph, weight);
  RouteJoiner joiner(problem, classes);
  const deform::DeformOptions complete = complete_deform_options(options.deform, roadmap, options.complete_nodes_per_subtask);
  const int preferred_parity = 0;  // sub-tasks 1, 3, ...: as many optima as the other parity, or one more when K is odd
  std::vector<std::pair<double, double>> popped_bounds;  // (sub-task bound, with the window bound) of every route taken
  auto last_report = Clock::now();
  out.stop_reason = "culled: every class left has a lower bound above the best cost";
  std::vector<RoadmapEdge> route;
  double lb = 0.0;
  double lowest_unsearched = std::numeric_limits<double>::infinity();
  double lowest_unsearched_not_left = std::numeric_limits<double>::infinity();  // ... but those that only left
  std::optional<WindowBounds> windows;
  if (options.bound_window >= 2 && K >= 2)
    windows.emplace(problem, joiner, options.bound_window, complete, weight, options.join_fraction, options.optimum_tolerance);
  std::set<std::vector<RoadmapEdge>> primed;  // classes whose optimum the priming found
  // the instantaneous path from start i of the priming: equally spaced on the start nodes, from a
  // fixed start (one path), backward from a fixed end, or the bi-directional join of both fixed ends
  auto priming_path = [&](int i) -> std::optional<Samples> {
    const JointVector* q0 = problem.fixed_end(0, 0);
    const JointVector* qf = problem.fixed_end(K - 1, 1);
    if (q0 || qf) {
      if (i > 0) return std::nullopt;
      if (!qf) return free_path(problem, 0.0, *q0, 1.0);
      if (!q0) return free_path(problem, 1.0, *qf, 0.0);
      instant::BidirectionalOptions bo;
      bo.criterion = problem.criterion;
      const auto r = instant::BidirectionalPlanner(chain, task, bo).connect(0.0, *q0, 1.0, *qf);
      return r.met ? std::optional<Samples>(r.samples) : std::nullopt;
    }
    const auto& starts = roadmap.node_paths.front();
    const auto& start = starts[static_cast<size_t>(i) % starts.size()];
    const double f = (i / static_cast<int>(starts.size()) + 0.5) /
                     std::ceil(static_cast<double>(options.prime_upper_bound) / static_cast<double>(starts.size()));
    auto path = free_path(problem, 0.0, start.configuration(start.lower_bound() + f * start.length()), 1.0);
    if (path && periodic) {
      const auto r = problem.route_of(*path);
      path = r ? joiner.close(*path, *r, options.join_fraction) : std::nullopt;
    }
    return path;
  };
  if (options.prime_upper_bound > 0) {
    const auto tp = Clock::now();
    for (int i = 0; i < options.prime_upper_bound; ++i) {
      const auto initial = priming_path(i);
      if (!initial) continue;
      const deform::DeformOutcome r = deform::deform_path(chain, task, *initial, complete);
      if (!deform::reached_optimiser(r.status)) continue;
      ++out.complete_deformations;
      const auto deformed_route = r.converged && r.stayed_in_class ? problem.route_of(r.path) : std::nullopt;
      if (!deformed_route) continue;
      LocalOptimum o{problem.route_text(*deformed_route), {}, r.cost, 0.0, r.path};
      for (const auto& e : *deformed_route) {
        o.edges.push_back(roadmap.graph->graph()[e].number);
        o.lower_bound += weight(e);
      }
      if (std::any_of(out.local_optima.begin(), out.local_optima.end(), [&](const auto& x) {
            return x.route == o.route && std::abs(x.cost - o.cost) <= options.optimum_tolerance * std::max(1.0, o.cost);
          }))
        continue;
      primed.insert(*deformed_route);
      if (r.cost < out.best_cost) out.best_cost = r.cost, out.best_path = r.path, out.best_route = o.route;
      out.local_optima.push_back(std::move(o));
    }
    out.seconds.deformation += since(tp);
    report("step 5", "primed upper bound " + std::to_string(out.best_cost) + " from " +
                         std::to_string(options.prime_upper_bound) + " instantaneous paths");
  }
  while (true) {
    const double next_lb = queue.peek_lower_bound();
    if (!std::isfinite(next_lb)) {
      out.stop_reason = "every class deformed";
      break;
    }
    if (options.cull && next_lb >= out.best_cost) break;
    if (elapsed() > options.time_budget) {
      out.stop_reason = "time budget";
      break;
    }
    if (options.max_deformed_classes > 0 && out.deformed_classes >= options.max_deformed_classes) {
      out.stop_reason = "max_deformed_classes";
      break;
    }
    queue.next(route, lb);
    const double subtask_bound = lb;
    if (windows) {
      const double lb2 = windows->route_bound(route, options.cull ? out.best_cost : std::numeric_limits<double>::infinity());
      if (options.cull && lb2 >= out.best_cost) {
        popped_bounds.emplace_back(subtask_bound, lb2);
        ++out.culled_by_window_bounds;
        continue;
      }
      lb = std::max(lb, lb2);
    }
    ++out.deformed_classes;
    popped_bounds.emplace_back(subtask_bound, lb);
    const std::string text = problem.route_text(route);
    const bool was_primed = primed.count(route) > 0;
    std::vector<LocalOptimum> in_class;
    bool searched = false;  // a deformation converged in the class
    bool left = false, not_converged = false;  // why not, if not
    for (int v = 0; v < options.initial_paths_per_class || (!searched && v < options.initial_paths_per_class + options.retry_initial_paths); ++v) {
      const auto tj = Clock::now();
      // variant 0: every sub-task optimum, rejoined around the coregular times; then Step 4's
      // joins of every other optimum (parities alternating, then second-best optima)
      std::optional<Samples> initial;
      if (v == 0) initial = joiner.join_all(route, options.join_fraction);
      if (v == 0 && !initial) initial = joiner.sweep_chain(route);
      if (v > 0 || !initial) {
        const int w = v == 0 ? 0 : v - 1;
        initial = joiner.build(route, w % 2 == 0 ? preferred_parity : 1 - preferred_parity, w / 2);
        if (v == 0 && !initial) initial = joiner.build(route, 1 - preferred_parity, 0);
      }
      if (initial && periodic) initial = joiner.close(*initial, route, options.join_fraction);
      out.seconds.join += since(tj);
      if (!initial) {
        if (!joiner.unavailable()) ++out.initial_path_failures;
        continue;
      }
      const auto td = Clock::now();
      const deform::DeformOutcome r = deform::deform_path(chain, task, *initial, complete);
      out.seconds.deformation += since(td);
      if (!deform::reached_optimiser(r.status)) {
        not_converged = true;
        continue;
      }
      ++out.complete_deformations;
      if (!r.converged) {
        not_converged = true;
        continue;
      }
      const auto deformed_route = problem.route_of(r.path);
      if (!r.stayed_in_class || !deformed_route || *deformed_route != route) {
        ++out.left_class;
        left = true;
        continue;
      }
      auto same = [&](const LocalOptimum& o) {
        return o.route == text && std::abs(o.cost - r.cost) <= options.optimum_tolerance * std::max(1.0, r.cost);
      };
      searched = true;
      const bool duplicate = std::any_of(in_class.begin(), in_class.end(), same) ||
                             std::any_of(out.local_optima.begin(), out.local_optima.end(), same);
      if (duplicate) continue;
      LocalOptimum o{text, {}, r.cost, lb, r.path};
      for (const auto& e : route) o.edges.push_back(roadmap.graph->graph()[e].number);
      if (r.cost < out.best_cost) {
        out.best_cost = r.cost;
        out.best_path = r.path;
        out.best_route = o.route;
      }
      in_class.push_back(std::move(o));
    }
    if (was_primed) {  // the priming found this class before its bound was known
      for (auto& o : out.local_optima)
        if (o.route == text) o.lower_bound = std::max(o.lower_bound, lb);
    }
    for (auto& o : in_class) out.local_optima.push_back(std::move(o));
    if (!searched && !was_primed) {  // not searched: it stays in the certificate
      ++out.unsearched_classes;
      lowest_unsearched = std::min(lowest_unsearched, lb);
      if (!left || not_converged) lowest_unsearched_not_left = std::min(lowest_unsearched_not_left, lb);
      if (out.unsearched.size() < 100)
        out.unsearched.push_back({text, lb, left ? "left its class" : not_converged ? "not converged" : "no initial path"});
    }
    if (options.progress && since(last_report) > options.progress_interval) {
      last_report = Clock::now();
      char line[200];
      std::snprintf(line, sizeof line, "%ld classes deformed, next lower bound %.6g, best cost %.6g", out.deformed_classes,
                    queue.peek_lower_bound(), out.best_cost);
      report("step 5", line);
    }
  }
  if (windows) {
    out.window_bounds_computed = windows->computed();
    out.window_bounds_failed = windows->failed();
    out.seconds.window_bounds = windows->seconds();
  }
  out.lower_bound_not_deformed = std::min(queue.peek_lower_bound(), lowest_unsearched);
  // promising: every class with a lower bound below the best cost, deformed or not; by the
  // sub-task bounds alone (the thesis's count) and with the window bounds of the routes taken
  for (const auto& [sub, with_windows] : popped_bounds) {
    if (sub < out.best_cost) ++out.promising_classes;
    if (with_windows < out.best_cost) ++out.promising_after_window_bounds;
  }
  long counted = 0;
  while (queue.peek_lower_bound() < out.best_cost) {  // routes never taken: their sub-task bound
    if (++counted > options.max_counted_routes) {
      out.promising_counted = false;
      break;
    }
    queue.next(route, lb);
    ++out.promising_classes;
    ++out.promising_after_window_bounds;
  }
  out.gap = std::isfinite(out.lower_bound_not_deformed) ? out.best_cost - out.lower_bound_not_deformed : 0.0;
  out.certified = std::isfinite(out.best_cost) && out.gap <= 0.0;
  out.lower_bound_without_left = std::min(queue.peek_lower_bound(), lowest_unsearched_not_left);
  out.certified_without_left = std::isfinite(out.best_cost) && out.best_cost <= out.lower_bound_without_left;
  std::sort(out.local_optima.begin(), out.local_optima.end(), [](const auto& a, const auto& b) { return a.cost < b.cost; });
  if (periodic) {  // back in the task's own time
    out.best_path = unshift(out.best_path, bt.shift, chain, task_in);
    for (auto& o : out.local_optima) o.path = unshift(o.path, bt.shift, chain, task_in);
  }
  out.seconds.total = elapsed();
  report("done", out.stop_reason + "; best cost " + std::to_string(out.best_cost) + ", " +
                     std::to_string(out.deformed_classes) + " classes deformed");
  return out;
}

}  // namespace bb::global
