#include "global/dynamic_programming.hpp"

#include "core/stopwatch.hpp"

#include <chrono>
#include <cmath>

#include "arms/arm_factory.hpp"
#include "rikc/actuator_map.hpp"
#include "rikc/task_space.hpp"

namespace bb::global {
namespace {
using Clock = std::chrono::steady_clock;
}  // namespace

void DpOptions::validate() const {
  if (times < 3) throw InvalidInput("dp.times: expected at least 3");
  if (times > 100000) throw InvalidInput("dp.times: expected at most 100000 (the grid grows with it), got " + std::to_string(times));
  if (!(spacing >= 1e-4)) throw InvalidInput("dp.spacing: expected an arc length of at least 1e-4 (the grid grows with its inverse)");
  if (search_seeds > 100000) throw InvalidInput("dp.search_seeds: expected at most 100000");
  if (!(max_joint_step > 0.0)) throw InvalidInput("dp.max_joint_step: expected a positive angle");
  if (search_seeds < 1) throw InvalidInput("dp.search_seeds: expected at least 1");
}

DpResult dynamic_programming(const rikc::Problem& problem_in, const SolveOptions& options_in, const DpOptions& dp,
                             const RunControl& control) {
  const SolveOptions options = free_end_options(options_in, problem_in, "the dynamic-programming baseline");
  const auto& chain = problem_in.chain();
  const auto& task = problem_in.task();
  const auto model_ptr = arms::bifurcation_model_for(chain, task.space());
  const auto& model = *model_ptr;
  dp.validate();
  const auto t_start = Clock::now();
  DpResult out;
  const int angles = chain.kinematic_joints();
  selfmotion::TraceOptions trace;
  trace.criterion = options.deform.criterion;
  selfmotion::SelfMotionTracer tracer(chain, task.space(), trace);
  // the grid
  std::vector<std::vector<JointVector>> grid(static_cast<size_t>(dp.times));
  auto finish_stopped = [&] {
    out.terminated = true;
    out.seconds_total = seconds_since(t_start);
    return out;
  };
  for (int i = 0; i < dp.times; ++i) {
    if (control.stop.should_stop()) return finish_stopped();
    if (i % 20 == 0) control.report({"dp", "grid", "self-motion manifolds at each time", static_cast<double>(i),
                                     static_cast<double>(dp.times), seconds_since(t_start)});
    const double t = static_cast<double>(i) / (dp.times - 1);
    TaskVector x;
    task.evaluate(t, x);
    selfmotion::ManifoldSearchOptions so;
    so.seeds = dp.search_seeds;
    for (const auto& p : selfmotion::find_self_motion_paths(tracer, x, so, control.stop)) {
      const int n = std::max(4, static_cast<int>(std::ceil(p.length() / dp.spacing)));
      for (int m = 0; m < (p.closed() ? n : n + 1); ++m)
        grid[static_cast<size_t>(i)].push_back(p.configuration(p.lower_bound() + p.length() * m / n));
    }
    if (control.stop.should_stop()) return finish_stopped();  // a search cut short: no verdict on it
    if (grid[static_cast<size_t>(i)].empty())
      throw InvalidInput("dp: no self-motion found at t = " + std::to_string(t) + " (raise dp.search_seeds)");
    out.states += static_cast<long>(grid[static_cast<size_t>(i)].size());
  }
  out.seconds_grid = seconds_since(t_start);
  // dynamic programming over the ladder graph
  const auto t_dp = Clock::now();
  const double dt = 1.0 / (dp.times - 1);
  std::vector<std::vector<double>> value(static_cast<size_t>(dp.times));
  std::vector<std::vector<int>> parent(static_cast<size_t>(dp.times));
  value[0].assign(grid[0].size(), 0.0);
  parent[0].assign(grid[0].size(), -1);
  JointMatrix W;
  JointVector d;
  for (int i = 1; i < dp.times; ++i) {
    if (control.stop.should_stop()) return finish_stopped();
    const auto& prev = grid[static_cast<size_t>(i - 1)];
    const auto& cur = grid[static_cast<size_t>(i)];
    auto& v = value[static_cast<size_t>(i)];
    auto& par = parent[static_cast<size_t>(i)];
    v.assign(cur.size(), std::numeric_limits<double>::infinity());
    par.assign(cur.size(), -1);
    for (size_t b = 0; b < cur.size(); ++b) {
      rikc::weighting_matrix(chain, options.deform.criterion, cur[b], W);
      for (size_t a = 0; a < prev.size(); ++a) {
        const double va = value[static_cast<size_t>(i - 1)][a];
        if (!std::isfinite(va)) continue;
        d = cur[b] - prev[a];
        bool near = true;
        for (int j = 0; j < angles && near; ++j) {
          d[j] = wrap_angle(d[j]);
          near = std::abs(d[j]) <= dp.max_joint_step;
        }
        if (!near) continue;
        const double c = va + 0.5 * d.dot(W * d) / dt;
        if (c < v[b]) v[b] = c, par[b] = static_cast<int>(a);
      }
    }
  }
  const auto& last = value.back();
  size_t best = 0;
  for (size_t b = 1; b < last.size(); ++b)
    if (last[b] < last[best]) best = b;
  if (!std::isfinite(last[best])) throw InvalidInput("dp: no grid path joins the task ends (raise dp.max_joint_step)");
  out.grid_cost = last[best];
  std::vector<int> index(static_cast<size_t>(dp.times));
  index.back() = static_cast<int>(best);
  for (int i = dp.times - 1; i > 0; --i)
    index[static_cast<size_t>(i - 1)] = parent[static_cast<size_t>(i)][static_cast<size_t>(index[static_cast<size_t>(i)])];
  for (int i = 0; i < dp.times; ++i) {
    instant::PathSample s;
    s.t = static_cast<double>(i) / (dp.times - 1);
    const JointVector& q = grid[static_cast<size_t>(i)][static_cast<size_t>(index[static_cast<size_t>(i)])];
    s.q = i == 0 ? q : lift_near(q, out.grid_path.back().q, angles);
    out.grid_path.push_back(s);
  }
  out.seconds_dp = seconds_since(t_dp);
  // the deformation, as for the bb-algorithm's complete paths
  const auto t_def = Clock::now();
  roadmap::RoadmapOptions ro = options.roadmap;
  ro.criterion = options.deform.criterion;
  const roadmap::Roadmap roadmap = roadmap::build_roadmap(chain, task, model, ro, control.stop);
  if (!roadmap.complete) return finish_stopped();
  GlobalProblem problem(chain, task, model, roadmap, options.deform.criterion);
  control.report({"dp", "deformation", "the grid path (grid cost " + std::to_string(out.grid_cost) + ")", 0.0,
                  std::numeric_limits<double>::quiet_NaN(), seconds_since(t_start)});
  const auto r = deform::deform_path(chain, task, out.grid_path,
                                     complete_deform_options(options.deform, roadmap, options.complete_nodes_per_subtask), control.stop);
  out.terminated = r.status == deform::DeformStatus::kTerminated;
  out.deformed = r.converged;
  if (r.converged) {
    out.cost = r.cost;
    out.path = r.path;
    const auto route = problem.route_of(r.path);
    out.route = route ? problem.route_text(*route) : "";
  }
  out.seconds_deformation = seconds_since(t_def);
  out.seconds_total = seconds_since(t_start);
  return out;
}

}  // namespace bb::global
