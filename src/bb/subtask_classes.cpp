#include "bb/subtask_classes.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <tuple>

namespace bb::global {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

TaskVector task_point(const rikc::TaskManipulationPath& task, double t) {
  TaskVector x;
  task.evaluate(t, x);
  return x;
}

// Sample configurations of a node's self-motion path.
std::vector<JointVector> node_samples(const selfmotion::SelfMotionPath& path, int n, double offset) {
  std::vector<JointVector> out;
  for (int i = 0; i < n; ++i) {
    const double f = path.closed() ? static_cast<double>(i) / n
                     : n == 1      ? 0.5
                                   : offset + (1.0 - 2.0 * offset) * i / (n - 1);
    out.push_back(path.configuration(path.lower_bound() + f * path.length()));
  }
  return out;
}

}  // namespace

void SubtaskSearchOptions::validate() const {
  if (samples_per_node < 1) throw InvalidInput("bb.samples_per_node: expected at least 1");
  if (!(bound_offset > 0.0 && bound_offset < 0.5)) throw InvalidInput("bb.bound_offset: expected a number in (0, 0.5)");
  if (seeds_per_class < 1) throw InvalidInput("bb.seeds_per_class: expected at least 1");
  if (nodes < 3) throw InvalidInput("bb.subtask_nodes: expected at least 3");
  if (!(optimum_tolerance > 0.0)) throw InvalidInput("bb.optimum_tolerance: expected a positive number");
}

std::optional<Samples> free_path(GlobalProblem& problem, double t_from, const JointVector& q, double t_to) {
  instant::InstantaneousOptions o;
  o.criterion = problem.criterion;
  o.t_start = t_from;
  o.t_stop = t_to;
  instant::InstantaneousPlanner planner(problem.chain, problem.task, o);
  auto r = planner.plan(q);
  if (!r.completed()) return std::nullopt;
  if (r.samples.front().t > r.samples.back().t) std::reverse(r.samples.begin(), r.samples.end());
  return std::move(r.samples);
}

std::optional<Samples> connect_subtask(GlobalProblem& problem, int k, const JointVector& qa, const JointVector& qb,
                                       const std::vector<int>& vias, const JointVector& end_shift) {
  const auto& s = problem.subtask(k);
  instant::BidirectionalOptions bo;
  bo.criterion = problem.criterion;
  instant::BidirectionalPlanner planner(problem.chain, problem.task, bo);
  Samples out;
  double t = s.t0;
  JointVector q = qa;
  const int n = static_cast<int>(vias.size());
  for (int i = 0; i <= n; ++i) {
    const double t_next = i < n ? s.t0 + (s.t1 - s.t0) * (i + 1) / (n + 1) : s.t1;
    const auto predicted = free_path(problem, t, q, t_next);
    const JointVector ref = predicted ? predicted->back().q : q;
    JointVector target;
    if (i < n) {
      target = lift_near(problem.model.connection_configuration(s.sheet, vias[static_cast<size_t>(i)], task_point(problem.task, t_next)),
                         ref, problem.angles());
    } else {
      target = lift_near(qb, ref, problem.angles());
      if (end_shift.size() == target.size()) target += end_shift;
    }
    const auto r = planner.connect(t, q, t_next, target);
    if (!r.met) return std::nullopt;
    append(out, r.samples);
    t = t_next;
    q = r.samples.back().q;
  }
  return out;
}

std::vector<SubtaskClassData> seed_subtask(GlobalProblem& problem, int k, const SubtaskSearchOptions& options,
                                           SubtaskSearchStats& stats) {
  const auto start_time = Clock::now();
  const auto& s = problem.subtask(k);
  const auto& start_nodes = problem.roadmap.node_paths[static_cast<size_t>(k)];
  const auto& end_nodes = problem.roadmap.node_paths[static_cast<size_t>(k + 1)];
  std::vector<SubtaskClassData> classes;
  auto keep = [&](const Samples& path) -> const SubtaskClassData* {
    const auto c = problem.classify(k, path);
    const auto edge = problem.edge_of(k, c);
    if (!edge) {
      ++stats.cycles;
      return nullptr;
    }
    auto it = std::find_if(classes.begin(), classes.end(), [&](const auto& d) { return d.key == c; });
    if (it == classes.end()) {
      classes.push_back({c, *edge, {}, {}});
      it = classes.end() - 1;
    }
    if (static_cast<int>(it->seeds.size()) < options.seeds_per_class) {
      it->seeds.push_back(path);
      ++stats.seeds;
    }
    return &*it;
  };
  const bool free_start = s.start_condition < 0, free_end = s.end_condition < 0;
  if (free_start || free_end) {
    // seeded from the samples of the constrained end (or the start of a whole task)
    const bool forward = free_end;
    const auto& nodes = forward ? start_nodes : end_nodes;
    for (const auto& node : nodes)
      for (const auto& q : node_samples(node, options.samples_per_node, options.bound_offset)) {
        ++stats.attempts;
        const auto path = forward ? free_path(problem, s.t0, q, s.t1) : free_path(problem, s.t1, q, s.t0);
        if (path) keep(*path);
      }
  } else {
    std::vector<std::vector<int>> via_plans{{}};
    if (problem.model.connection_paths(s.sheet) >= 2) via_plans = {{}, {0}, {1}, {0, 1}, {1, 0}};
    std::vector<JointVector> shifts{JointVector()};
    for (const auto& p : problem.period_shifts(k))
      for (const double sign : {1.0, -1.0}) {
        const JointVector d = sign * p;
        if (std::none_of(shifts.begin() + 1, shifts.end(), [&](const auto& e) { return (e - d).norm() < 1e-6; }))
          shifts.push_back(d);
      }
    // the class each (start node, end node, via plan, shift) strategy led to first
    std::map<std::tuple<int, int, size_t, size_t>, roadmap::SubtaskClass> strategy_class;
    for (int a = 0; a < static_cast<int>(start_nodes.size()); ++a) {
      const auto qa_list = node_samples(start_nodes[static_cast<size_t>(a)], options.samples_per_node, options.bound_offset);
      for (int b = 0; b < static_cast<int>(end_nodes.size()); ++b) {
        const auto qb_list = node_samples(end_nodes[static_cast<size_t>(b)], options.samples_per_node, options.bound_offset);
        for (size_t v = 0; v < via_plans.size(); ++v)
          for (size_t sh = 0; sh < shifts.size(); ++sh) {
            const auto key = std::make_tuple(a, b, v, sh);
            for (const auto& qa : qa_list)
              for (const auto& qb : qb_list) {
                const auto known = strategy_class.find(key);
                if (known != strategy_class.end()) {
                  const auto it = std::find_if(classes.begin(), classes.end(), [&](const auto& d) { return d.key == known->second; });
                  if (it != classes.end() && static_cast<int>(it->seeds.size()) >= options.seeds_per_class) continue;
                }
                ++stats.attempts;
                const auto path = connect_subtask(problem, k, qa, qb, via_plans[v], shifts[sh]);
                if (!path) continue;
                const auto* d = keep(*path);
                if (d && known == strategy_class.end()) strategy_class[key] = d->key;
              }
          }
      }
    }
  }
  stats.seed_seconds += since(start_time);
  return classes;
}

void deform_subtask(GlobalProblem& problem, int k, std::vector<SubtaskClassData>& classes,
                    const SubtaskSearchOptions& options, const deform::DeformOptions& deform, SubtaskSearchStats& stats) {
  const auto start_time = Clock::now();
  const auto& s = problem.subtask(k);
  const double dt = s.t1 - s.t0;
  const auto window = problem.task.window(s.t0, s.t1);
  deform::DeformOptions d = deform;
  d.boundary = deform::PathBoundary::kFree;
  d.nodes = options.nodes;
  d.required_times.clear();
  for (auto& c : classes) {
    for (const auto& seed : c.seeds) {
      ++stats.deformations;
      deform::DeformOutcome r;
      try {
        r = deform::deform_path(problem.chain, window, to_window(seed, s.t0, s.t1), d);
      } catch (const InvalidInput&) {
        ++stats.not_converged;
        continue;
      }
      if (!r.converged) {
        ++stats.not_converged;
        continue;
      }
      Samples path = from_window(r.path, s.t0, s.t1);
      if (!r.stayed_in_class || !(problem.classify(k, path) == c.key)) {
        ++stats.left_class;
        continue;
      }
      const double cost = r.cost / dt;  // (3.2) over [t0, t1] from the window's time
      bool duplicate = false;
      for (auto& o : c.optima)
        if (std::abs(o.cost - cost) <= options.optimum_tolerance * std::max(1.0, cost) ||
            path_distance(o.path, path, s.t0, s.t1, problem.angles()) < options.optimum_distance) {
          duplicate = true;
          if (cost < o.cost) o = {std::move(path), cost};
          break;
        }
      if (!duplicate) c.optima.push_back({std::move(path), cost});
    }
    std::sort(c.optima.begin(), c.optima.end(), [](const auto& a, const auto& b) { return a.cost < b.cost; });
  }
  stats.deform_seconds += since(start_time);
}

}  // namespace bb::global
