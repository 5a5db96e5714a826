#include "bb/bb_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <tuple>
#include <set>

#include "bb/route_search.hpp"
#include "instant/start_projection.hpp"

namespace bb::global {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

class Joiner {
 public:
  Joiner(GlobalProblem& problem, const std::vector<std::vector<SubtaskClassData>>& classes) : p_(problem), classes_(classes) {}

  const SubtaskClassData& data(int k, const RoadmapEdge& e) const {
    for (const auto& c : classes_[static_cast<size_t>(k)])
      if (c.edge == e) return c;
    throw InvalidInput("bb: internal: a route edge without class data");
  }

  // Every sub-task optimum of the route, each trimmed by `fraction` of the shorter neighbouring
  // sub-task around every coregular time and rejoined there by a short bi-directional path across
  // the bifurcation branch they share: a smooth path next to the class optimum, so its deformation
  // converges in few iterations. nullopt when a join misses or leaves the class.
  std::optional<Samples> join_all(const std::vector<RoadmapEdge>& route, double fraction) {
    return join_range(route, 0, fraction);
  }

  // The same over the sub-tasks k0, ..., k0 + edges.size() - 1 (free ends at both).
  std::optional<Samples> join_range(const std::vector<RoadmapEdge>& edges, int k0, double fraction) {
    const int K = k0 + static_cast<int>(edges.size());
    instant::BidirectionalOptions bo;
    bo.criterion = p_.criterion;
    instant::BidirectionalPlanner planner(p_.chain, p_.task, bo);
    instant::ProjectionOptions po;
    po.tolerance = 1e-3;
    auto on_task = [&](const Samples& piece, double t) {
      TaskVector x;
      p_.task.evaluate(t, x);
      return instant::project_onto_task_point(p_.chain, p_.task.space(), x, interpolate(piece, t), po).q;
    };
    Samples path;
    double t_from = p_.subtask(k0).t0;
    for (int k = k0; k < K; ++k) {
      const auto& d = data(k, edges[static_cast<size_t>(k - k0)]);
      if (d.optima.empty()) return std::nullopt;
      Samples piece = d.optima.front().path;
      const auto& s = p_.subtask(k);
      const double t_to =
          k + 1 < K ? s.t1 - fraction * std::min(s.t1 - s.t0, p_.subtask(k + 1).t1 - p_.subtask(k + 1).t0) : s.t1;
      try {
        if (!path.empty()) {  // the join from the previous piece across the coregular time s.t0
          lift_path_near(piece, path.back().q, p_.angles());
          const auto r = planner.connect(path.back().t, path.back().q, t_from, on_task(piece, t_from));
          if (!r.met) return std::nullopt;
          append(path, r.samples);
        }
        Samples kept;
        if (path.empty()) kept.push_back(piece.front());
        else kept.push_back({t_from, path.back().q, {}, 0.0, 0.0, 0});
        for (const auto& smp : piece)
          if (smp.t > t_from + 1e-12 && smp.t < t_to - 1e-12) kept.push_back(smp);
        instant::PathSample last = piece.back();
        if (k + 1 < K) last = {t_to, on_task(piece, t_to), {}, 0.0, 0.0, 0};
        kept.push_back(last);
        append(path, kept);
      } catch (const InvalidInput&) {
        return std::nullopt;
      }
      if (k + 1 < K) t_from = s.t1 + fraction * std::min(s.t1 - s.t0, p_.subtask(k + 1).t1 - p_.subtask(k + 1).t0);
    }
    for (int k = k0; k < K; ++k) {
      const auto e = p_.edge_of(k, p_.classify(k, path));
      if (!e || *e != edges[static_cast<size_t>(k - k0)]) return std::nullopt;
    }
    return path;
  }

  // Step 4: the optima of sub-tasks k = parity, parity + 2, ... joined within the route's classes;
  // `variant` > 0 takes the second-best optimum of the variant-th used sub-task that has one.
  std::optional<Samples> build(const std::vector<RoadmapEdge>& route, int parity, int variant) {
    unavailable_ = false;
    const int K = p_.subtasks();
    std::vector<const SubtaskClassData*> c(static_cast<size_t>(K));
    for (int k = 0; k < K; ++k) c[static_cast<size_t>(k)] = &data(k, route[static_cast<size_t>(k)]);
    auto used = [&](int k) { return k % 2 == parity && !c[static_cast<size_t>(k)]->optima.empty(); };
    std::vector<size_t> choice(static_cast<size_t>(K), 0);
    if (variant > 0) {
      int seen = 0;
      for (int k = 0; k < K; ++k)
        if (used(k) && c[static_cast<size_t>(k)]->optima.size() > 1 && ++seen == variant) choice[static_cast<size_t>(k)] = 1;
      if (seen < variant) {
        unavailable_ = true;
        return std::nullopt;
      }
    }
    Samples path;
    for (int k = 0; k < K; ++k) {
      const auto& d = *c[static_cast<size_t>(k)];
      if (used(k)) {
        Samples seg = d.optima[choice[static_cast<size_t>(k)]].path;
        if (!path.empty()) {
          lift_path_near(seg, path.back().q, p_.angles());
          if ((seg.front().q - path.back().q).norm() > 1e-6) return std::nullopt;
        }
        append(path, seg);
        continue;
      }
      const auto& s = p_.subtask(k);
      const bool next_used = k + 1 < K && used(k + 1);
      const JointVector* next_start = next_used ? &c[static_cast<size_t>(k + 1)]->optima[choice[static_cast<size_t>(k + 1)]].path.front().q : nullptr;
      std::optional<Samples> seg;
      if (path.empty()) {
        if (next_start) {
          seg = free_path(p_, s.t1, *next_start, s.t0);
        } else if (!d.seeds.empty()) {
          seg = d.seeds.front();
        }
        if (seg && !(p_.classify(k, *seg) == d.key)) seg.reset();
      } else if (k == K - 1) {
        seg = free_path(p_, s.t0, path.back().q, s.t1);
        if (seg && !(p_.classify(k, *seg) == d.key)) seg.reset();
      } else {
        const JointVector target = next_start ? *next_start : d.seeds.front().back().q;
        seg = sweep_subtask(p_, k, path.back().q, target, d.key.crossings);  // an inner sub-task: coregular at both ends
        if (seg && !(p_.classify(k, *seg) == d.key)) seg.reset();
      }
      if (!seg) return std::nullopt;
      append(path, *seg);
    }
    return path;
  }

  // Sub-task k's optimum in class a continued through sub-task k + 1 in class b: a sweep to the end
  // of b's optimum (a free path when k + 1 ends at the task end).
  std::optional<Samples> optimum_then_sweep(int k, const RoadmapEdge& a, const RoadmapEdge& b) {
    const auto& da = data(k, a);
    const auto& db = data(k + 1, b);
    if (da.optima.empty() || db.optima.empty()) return std::nullopt;
    Samples path = da.optima.front().path;
    const auto& s = p_.subtask(k + 1);
    std::optional<Samples> seg;
    if (s.start_condition >= 0 && s.end_condition >= 0) seg = sweep_subtask(p_, k + 1, path.back().q, db.optima.front().path.back().q, db.key.crossings);
    else if (s.end_condition < 0) seg = free_path(p_, s.t0, path.back().q, s.t1);
    if (!seg) return std::nullopt;
    append(path, *seg);
    for (int j = k; j <= k + 1; ++j) {
      const auto e = p_.edge_of(j, p_.classify(j, path));
      if (!e || *e != (j == k ? a : b)) return std::nullopt;
    }
    return path;
  }

  // A chain of sweeps: sub-task 1's optimum, then each coregular sub-task swept in its class from
  // where the path is to the end of that sub-task's optimum, the last one a free path.
  std::optional<Samples> sweep_chain(const std::vector<RoadmapEdge>& route) {
    const int K = p_.subtasks();
    Samples path;
    for (int k = 0; k < K; ++k) {
      const auto& d = data(k, route[static_cast<size_t>(k)]);
      if (d.optima.empty()) return std::nullopt;
      if (path.empty()) {
        path = d.optima.front().path;
        continue;
      }
      const auto& s = p_.subtask(k);
      std::optional<Samples> seg;
      if (s.start_condition >= 0 && s.end_condition >= 0)
        seg = sweep_subtask(p_, k, path.back().q, d.optima.front().path.back().q, d.key.crossings);
      else if (s.end_condition < 0)
        seg = free_path(p_, s.t0, path.back().q, s.t1);
      if (!seg || !(p_.classify(k, *seg) == d.key)) return std::nullopt;
      append(path, *seg);
    }
    return path;
  }

  bool unavailable() const { return unavailable_; }  ///< the last build asked for a variant that does not exist

 private:
  GlobalProblem& p_;
  const std::vector<std::vector<SubtaskClassData>>& classes_;
  bool unavailable_ = false;
};

// Lower bounds from consecutive pairs of sub-tasks (our addition to Step 3): the optimum over
// [t_k, t_{k+2}] with free ends in the class pair (e_k, e_{k+1}) is continuous at the coregular
// time between them, which the two free-end optima are not; a free-end sub-task optimum can hug the
// pinch of a bifurcation branch from both sides (the C2 classes that wrap once cost little alone),
// the pair cannot. A route's pair bound is the larger of the two partitions into pairs (plus a
// single sub-task at one end). Pair optima are computed when a route first needs them.
class PairBounds {
 public:
  PairBounds(GlobalProblem& problem, Joiner& joiner, const SubtaskSearchOptions& subtask, const deform::DeformOptions& base,
             std::function<double(const RoadmapEdge&)> weight, double fraction)
      : p_(problem), joiner_(joiner), subtask_(subtask), base_(base), weight_(std::move(weight)), fraction_(fraction) {}

  double route_bound(const std::vector<RoadmapEdge>& route) {
    const int K = static_cast<int>(route.size());
    double best = 0.0;
    for (int offset = 0; offset < 2; ++offset) {
      double sum = 0.0;
      int k = 0;
      if (offset == 1) sum += weight_(route[0]), k = 1;
      for (; k + 1 < K; k += 2) sum += pair(k, route[static_cast<size_t>(k)], route[static_cast<size_t>(k + 1)]);
      if (k < K) sum += weight_(route[static_cast<size_t>(k)]);
      best = std::max(best, sum);
    }
    return best;
  }
  [[nodiscard]] long computed() const { return static_cast<long>(memo_.size()); }
  [[nodiscard]] long failed() const { return failed_; }
  double seconds = 0.0;

 private:
  double pair(int k, const RoadmapEdge& a, const RoadmapEdge& b) {
    const auto key = std::make_tuple(k, a, b);
    if (const auto it = memo_.find(key); it != memo_.end()) return it->second;
    const auto t_start = Clock::now();
    const double singles = weight_(a) + weight_(b);
    double bound = singles;
    auto seed = joiner_.join_range({a, b}, k, fraction_);
    if (!seed) seed = joiner_.optimum_then_sweep(k, a, b);
    if (seed) {
      const double t0 = p_.subtask(k).t0, tm = p_.subtask(k).t1, t1 = p_.subtask(k + 1).t1;
      deform::DeformOptions d = base_;
      d.boundary = deform::PathBoundary::kFree;
      d.required_times.clear();
      d.node_times.clear();
      const int n = subtask_.nodes - 1;
      for (int i = 0; i < n; ++i) d.node_times.push_back((tm - t0) / (t1 - t0) * i / n);
      for (int i = 0; i < n; ++i) d.node_times.push_back((tm - t0) / (t1 - t0) + (t1 - tm) / (t1 - t0) * i / n);
      d.node_times.push_back(1.0);
      d.nodes = static_cast<int>(d.node_times.size());
      try {
        const auto r = deform::deform_path(p_.chain, p_.task.window(t0, t1), to_window(*seed, t0, t1), d);
        const Samples path = from_window(r.path, t0, t1);
        const auto ea = p_.edge_of(k, p_.classify(k, path)), eb = p_.edge_of(k + 1, p_.classify(k + 1, path));
        if (r.converged && r.stayed_in_class && ea && *ea == a && eb && *eb == b) bound = std::max(singles, r.cost / (t1 - t0));
        else ++failed_;
      } catch (const InvalidInput&) {
        ++failed_;
      }
    } else {
      ++failed_;
    }
    memo_[key] = bound;
    seconds += since(t_start);
    return bound;
  }

  GlobalProblem& p_;
  Joiner& joiner_;
  const SubtaskSearchOptions& subtask_;
  const deform::DeformOptions& base_;
  std::function<double(const RoadmapEdge&)> weight_;
  double fraction_;
  std::map<std::tuple<int, RoadmapEdge, RoadmapEdge>, double> memo_;
  long failed_ = 0;
};

}  // namespace

void BbOptions::validate() const {
  roadmap.validate();
  subtask.validate();
  deform.validate();
  if (initial_paths_per_class < 1) throw InvalidInput("bb.initial_paths_per_class: expected at least 1");
  if (complete_nodes_per_subtask < 2) throw InvalidInput("bb.complete_nodes_per_subtask: expected at least 2");
  if (!(time_budget > 0.0)) throw InvalidInput("bb.time_budget: expected a positive number of seconds");
  if (max_deformed_classes < 0) throw InvalidInput("bb.max_deformed_classes: expected 0 (no limit) or more");
  if (deform.boundary != deform::PathBoundary::kFree)
    throw InvalidInput("deform.boundary: the bb-algorithm supports free task ends (fixed and periodic ends are not implemented yet)");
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

BbResult solve(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
               const roadmap::BifurcationModel& model, const BbOptions& options) {
  options.validate();
  const auto t_start = Clock::now();
  auto elapsed = [&] { return since(t_start); };
  BbResult out;
  // Step 1
  roadmap::RoadmapOptions ro = options.roadmap;
  ro.criterion = options.deform.criterion;
  const roadmap::Roadmap roadmap = roadmap::build_roadmap(chain, task, model, ro);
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
  auto weight = [&](const RoadmapEdge& e) {
    const int k = roadmap.graph->graph()[e].subtask;
    for (const auto& c : classes[static_cast<size_t>(k)])
      if (c.edge == e) return c.lower_bound();
    return 0.0;  // a class without an optimum: no bound (0 keeps the certificate valid)
  };
  RouteQueue queue(*roadmap.graph, weight);
  Joiner joiner(problem, classes);
  const deform::DeformOptions complete = complete_deform_options(options.deform, roadmap, options.complete_nodes_per_subtask);
  const int preferred_parity = 0;  // sub-tasks 1, 3, ...: as many optima as the other parity, or one more when K is odd
  std::vector<double> deformed_bounds;
  auto last_report = Clock::now();
  out.stop_reason = "culled: every class left has a lower bound above the best cost";
  std::vector<RoadmapEdge> route;
  double lb = 0.0;
  double lowest_unsearched = std::numeric_limits<double>::infinity();
  std::optional<PairBounds> pairs;
  if (options.pair_bounds && K >= 2) pairs.emplace(problem, joiner, options.subtask, options.deform, weight, options.join_fraction);
  std::set<std::vector<RoadmapEdge>> primed;  // classes whose optimum the priming found
  if (options.prime_upper_bound > 0) {
    const auto tp = Clock::now();
    const auto& starts = roadmap.node_paths.front();
    for (int i = 0; i < options.prime_upper_bound; ++i) {
      const auto& start = starts[static_cast<size_t>(i) % starts.size()];
      const double f = (i / static_cast<int>(starts.size()) + 0.5) /
                       std::ceil(static_cast<double>(options.prime_upper_bound) / static_cast<double>(starts.size()));
      const auto initial = free_path(problem, 0.0, start.configuration(start.lower_bound() + f * start.length()), 1.0);
      if (!initial) continue;
      deform::DeformOutcome r;
      try {
        r = deform::deform_path(chain, task, *initial, complete);
      } catch (const InvalidInput&) {
        continue;
      }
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
    if (pairs) {
      const double lb2 = pairs->route_bound(route);
      if (options.cull && lb2 >= out.best_cost) {
        ++out.culled_by_pair_bounds;
        continue;
      }
      lb = std::max(lb, lb2);
    }
    ++out.deformed_classes;
    deformed_bounds.push_back(lb);
    std::vector<LocalOptimum> in_class;
    bool searched = false;  // a deformation converged in the class
    for (int v = 0; v < options.initial_paths_per_class; ++v) {
      const auto tj = Clock::now();
      // variant 0: every sub-task optimum, rejoined around the coregular times; then Step 4's
      // joins of every other optimum (parities alternating, then second-best optima)
      std::optional<Samples> initial;
      if (v == 0) initial = joiner.join_all(route, options.join_fraction);
      if (v == 0 && !initial) initial = joiner.sweep_chain(route);
      if (v > 0 || !initial) {
        const int w = v == 0 ? 0 : v - 1;
        initial = joiner.build(route, w % 2 == 0 ? preferred_parity : 1 - preferred_parity, w / 2);
      }
      out.seconds.join += since(tj);
      if (!initial) {
        if (!joiner.unavailable()) ++out.initial_path_failures;
        continue;
      }
      const auto td = Clock::now();
      deform::DeformOutcome r;
      try {
        r = deform::deform_path(chain, task, *initial, complete);
      } catch (const InvalidInput&) {
        out.seconds.deformation += since(td);
        continue;
      }
      out.seconds.deformation += since(td);
      ++out.complete_deformations;
      if (!r.converged) continue;
      const auto deformed_route = problem.route_of(r.path);
      if (!r.stayed_in_class || !deformed_route || *deformed_route != route) {
        ++out.left_class;
        continue;
      }
      const std::string text = problem.route_text(route);
      auto same = [&](const LocalOptimum& o) {
        return o.route == text && std::abs(o.cost - r.cost) <= options.optimum_tolerance * std::max(1.0, r.cost);
      };
      searched = true;
      const bool duplicate = std::any_of(in_class.begin(), in_class.end(), same) ||
                             std::any_of(out.local_optima.begin(), out.local_optima.end(), same);
      if (duplicate) continue;
      LocalOptimum o{problem.route_text(route), {}, r.cost, lb, r.path};
      for (const auto& e : route) o.edges.push_back(roadmap.graph->graph()[e].number);
      if (r.cost < out.best_cost) {
        out.best_cost = r.cost;
        out.best_path = r.path;
        out.best_route = o.route;
      }
      in_class.push_back(std::move(o));
    }
    for (auto& o : in_class) out.local_optima.push_back(std::move(o));
    if (!searched && !primed.count(route)) {  // not searched: it stays in the certificate
      ++out.unsearched_classes;
      lowest_unsearched = std::min(lowest_unsearched, lb);
    }
    if (options.progress && since(last_report) > options.progress_interval) {
      last_report = Clock::now();
      char line[200];
      std::snprintf(line, sizeof line, "%ld classes deformed, next lower bound %.6g, best cost %.6g", out.deformed_classes,
                    queue.peek_lower_bound(), out.best_cost);
      report("step 5", line);
    }
  }
  if (pairs) {
    out.pair_bounds_computed = pairs->computed();
    out.pair_bounds_failed = pairs->failed();
    out.seconds.pair_bounds = pairs->seconds;
  }
  out.lower_bound_not_deformed = std::min(queue.peek_lower_bound(), lowest_unsearched);
  // promising: every class with a lower bound below the best cost, deformed or not
  out.promising_classes = static_cast<std::uint64_t>(
      std::count_if(deformed_bounds.begin(), deformed_bounds.end(), [&](double b) { return b < out.best_cost; }));
  long counted = 0;
  while (queue.peek_lower_bound() < out.best_cost) {
    if (++counted > options.max_counted_routes) {
      out.promising_counted = false;
      break;
    }
    queue.next(route, lb);
    ++out.promising_classes;
  }
  out.gap = std::isfinite(out.lower_bound_not_deformed) ? out.best_cost - out.lower_bound_not_deformed : 0.0;
  out.certified = std::isfinite(out.best_cost) && out.gap <= 0.0;
  std::sort(out.local_optima.begin(), out.local_optima.end(), [](const auto& a, const auto& b) { return a.cost < b.cost; });
  out.seconds.total = elapsed();
  report("done", out.stop_reason + "; best cost " + std::to_string(out.best_cost) + ", " +
                     std::to_string(out.deformed_classes) + " classes deformed");
  return out;
}

}  // namespace bb::global
