#include "global/multistart.hpp"

#include "core/stopwatch.hpp"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>

#include "arms/arm_factory.hpp"

namespace bb::global {
namespace {
using Clock = std::chrono::steady_clock;
}  // namespace

void MultistartOptions::validate() const {
  if (seeds < 1) throw InvalidInput("multistart.seeds (or --seeds): expected at least 1, got " + std::to_string(seeds));
  if (!(optimum_tolerance > 0.0)) throw InvalidInput("multistart.optimum_tolerance: expected a positive number");
  if (!(time_budget > 0.0)) throw InvalidInput("multistart time_budget: expected a positive number of seconds");
}

void record_seed_optimum(MultistartResult& out, const std::string& route, double cost, const Samples& path, double tolerance) {
  out.costs.push_back(cost);
  auto it = std::find_if(out.distinct_optima.begin(), out.distinct_optima.end(), [&](const auto& o) {
    return o.route == route && std::abs(o.cost - cost) <= tolerance * std::max(1.0, cost);
  });
  if (it == out.distinct_optima.end()) out.distinct_optima.push_back({route, cost, 1, path});
  else ++it->seeds;
  if (cost < out.best_cost) {
    out.best_cost = cost;
    out.best_path = path;
    out.best_route = route;
  }
}

MultistartResult multistart(const rikc::Problem& problem_in, const SolveOptions& options_in, const MultistartOptions& ms,
                            const RunControl& control) {
  const SolveOptions options = free_end_options(options_in, problem_in, "the multi-start baseline");
  const auto& chain = problem_in.chain();
  const auto& task = problem_in.task();
  const auto model_ptr = arms::bifurcation_model_for(chain, task.space());
  const auto& model = *model_ptr;
  ms.validate();
  const auto t_start = Clock::now();
  const TerminationCondition stop = control.stop.within(ms.time_budget);
  MultistartResult out;
  roadmap::RoadmapOptions ro = options.roadmap;
  ro.criterion = options.deform.criterion;
  const roadmap::Roadmap roadmap = roadmap::build_roadmap(chain, task, model, ro, stop);
  if (!roadmap.complete) {
    out.terminated = true;
    out.seconds_roadmap = out.seconds_total = seconds_since(t_start);
    return out;
  }
  GlobalProblem problem(chain, task, model, roadmap, options.deform.criterion);
  const deform::DeformOptions complete = complete_deform_options(options.deform, roadmap, options.complete_nodes_per_subtask);
  out.seconds_roadmap = seconds_since(t_start);
  // equally spaced by arc length over the start node paths
  const auto& starts = roadmap.node_paths.front();
  double total = 0.0;
  for (const auto& p : starts) total += p.length();
  for (int i = 0; i < ms.seeds; ++i) {
    if (stop.should_stop()) {
      out.terminated = true;
      break;
    }
    ++out.seeds;
    double s = total * (i + 0.5) / ms.seeds;
    size_t m = 0;
    while (m + 1 < starts.size() && s > starts[m].length()) s -= starts[m++].length();
    const JointVector q0 = starts[m].configuration(starts[m].lower_bound() + s);
    const auto ti = Clock::now();
    instant::InstantaneousOptions io;
    io.criterion = options.deform.criterion;
    instant::InstantaneousPlanner planner(chain, task, io);
    const auto r = planner.plan(q0, stop);
    out.seconds_instantaneous += seconds_since(ti);
    if (!r.completed()) continue;
    ++out.completed;
    out.initial_cost_min = std::min(out.initial_cost_min, r.cost);
    out.initial_cost_max = std::max(out.initial_cost_max, r.cost);
    const auto td = Clock::now();
    const deform::DeformOutcome d = deform::deform_path(chain, task, r.samples, complete, stop);
    out.seconds_deformation += seconds_since(td);
    if (d.status == deform::DeformStatus::kTerminated) out.terminated = true;
    if (!d.converged) continue;
    ++out.deformed;
    const auto route = problem.route_of(d.path);
    record_seed_optimum(out, route ? problem.route_text(*route) : "", d.cost, d.path, ms.optimum_tolerance);
    if ((i + 1) % 50 == 0) {
      char line[160];
      std::snprintf(line, sizeof line, "%zu distinct optima, best cost %.6g", out.distinct_optima.size(), out.best_cost);
      control.report({"multistart", "seeds", line, static_cast<double>(i + 1), static_cast<double>(ms.seeds), seconds_since(t_start)});
    }
  }
  std::sort(out.distinct_optima.begin(), out.distinct_optima.end(), [](const auto& a, const auto& b) { return a.cost < b.cost; });
  out.seconds_total = seconds_since(t_start);
  return out;
}

}  // namespace bb::global
