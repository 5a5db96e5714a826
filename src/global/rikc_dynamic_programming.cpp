#include "global/rikc_dynamic_programming.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <string>

#include "arms/planar_3r_vsa/rikc_self_motion_manifolds.hpp"
#include "core/error.hpp"
#include "global/rikc_step_cost.hpp"
#include "global/rikc_task_ends.hpp"
#include "rikc/actuator_map.hpp"

namespace bb::global {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int modulo(int k, int m) { return ((k % m) + m) % m; }

struct State {
  JointVector q;
  int elbow = 0;
  int cell = -1;     ///< its grid cell, -1 for a fixed end (off the grid)
};

struct Slice {
  double t = 0.0;
  std::vector<State> states;
  std::vector<int> at_cell;  ///< state index of cell elbow * K + k (-1: infeasible); empty for a fixed end
};

/// The steps into each state of the next slice: from[begin[b] .. begin[b + 1]), with their costs.
struct Gap {
  std::vector<int> begin, from;
  std::vector<double> cost;
};

}  // namespace

DpResult rikc_dynamic_programming(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                                  const deform::DeformOptions& deform, const rikc::EndConditions& ends, const DpOptions& dp,
                                  const RunControl& control) {
  dp.validate();
  deform.validate();
  const auto t_start = std::chrono::steady_clock::now();
  const TerminationCondition& stop = control.stop;
  DpResult out;
  const auto finish_stopped = [&] {
    out.terminated = true;
    out.seconds_total = since(t_start);
    return out;
  };
  const arms::RikcSelfMotionManifolds manifolds(chain);
  const RikcTaskEnds at = rikc_task_ends(manifolds, task, deform.boundary, ends, "dp");
  const bool periodic = at.periodic, fixed_start = at.fixed_start, fixed_end = at.fixed_end;
  const int np = chain.kinematic_joints();
  const int K = std::max(16, static_cast<int>(std::ceil(kTwoPi / dp.spacing - 1e-9)));  // cells per turn
  const double h = kTwoPi / K;
  const double psi_of_cell = -std::numbers::pi;  // cell k at psi_of_cell + k h
  const int T = dp.times;
  const auto time_of = [&](int i) { return static_cast<double>(i) / (T - 1); };
  // the grid: both elbow poses' feasible samples, or the fixed configuration
  const auto fixed_state = [&](const JointVector& q) {  // (feasible, of the elbow pose at.elbow: rikc_task_ends)
    State s;
    s.q = q;
    s.elbow = static_cast<int>(*at.elbow);
    return s;
  };
  std::vector<Slice> slices(static_cast<size_t>(T));
  for (int i = 0; i < T; ++i) {
    if (stop.should_stop()) return finish_stopped();
    if (i % 50 == 0)
      control.report({"dp", "grid", "feasible configurations at each time", static_cast<double>(i), static_cast<double>(T),
                      since(t_start)});
    Slice& slice = slices[static_cast<size_t>(i)];
    slice.t = time_of(i);
    TaskVector x;
    task.evaluate(slice.t, x);
    manifolds.require_dexterous(Vector2(x[0], x[1]), slice.t);
    if (i == 0 && fixed_start) {
      slice.states.push_back(fixed_state(*ends.start));
    } else if (i == T - 1 && fixed_end) {
      slice.states.push_back(fixed_state(*ends.end));
    } else if (i == T - 1 && periodic) {
      slice.states = slices.front().states;  // the same task point: the same states, index for index
      slice.at_cell = slices.front().at_cell;
    } else {
      slice.at_cell.assign(static_cast<size_t>(2 * K), -1);
      for (int e = 0; e < 2; ++e)
        for (int k = 0; k < K; ++k) {
          State s;
          s.q.resize(chain.joint_coordinates());
          s.elbow = e;
          s.cell = k;
          if (!manifolds.configuration(x, static_cast<arms::Elbow>(e), psi_of_cell + k * h, s.q) || !manifolds.within_limits(s.q)) continue;
          slice.at_cell[static_cast<size_t>(e * K + k)] = static_cast<int>(slice.states.size());
          slice.states.push_back(s);
        }
    }
    if (slice.states.empty())
      throw InvalidInput("dp: no feasible configuration at t = " + std::to_string(slice.t) +
                         " (every sample of both elbow poses leaves the limits; lower dp.spacing)");
    out.states += static_cast<long>(slice.states.size());
  }
  // the steps, gap by gap (CSR by destination)
  const int window = static_cast<int>(std::ceil(np * dp.max_joint_step / h));  // |dpsi| <= np max_joint_step
  std::vector<Gap> gaps(static_cast<size_t>(T - 1));
  RikcStepScratch scratch;
  for (int j = 0; j + 1 < T; ++j) {
    if (stop.should_stop()) return finish_stopped();
    const Slice& A = slices[static_cast<size_t>(j)];
    const Slice& B = slices[static_cast<size_t>(j + 1)];
    const double dt = B.t - A.t;
    Gap& g = gaps[static_cast<size_t>(j)];
    g.begin.assign(1, 0);
    const auto consider = [&](int a, const State& sb) {
      const State& sa = A.states[static_cast<size_t>(a)];
      if (sa.elbow != sb.elbow) return;
      for (int i = 0; i < np; ++i)
        if (std::abs(std::remainder(sb.q[i] - sa.q[i], kTwoPi)) > dp.max_joint_step) return;
      g.from.push_back(a);
      g.cost.push_back(rikc_step_cost(chain, deform.criterion, sa.q, sb.q, dt, scratch));
    };
    for (const State& sb : B.states) {
      if (!A.at_cell.empty() && sb.cell >= 0 && 2 * window + 1 < K) {
        for (int dk = -window; dk <= window; ++dk) {
          const int a = A.at_cell[static_cast<size_t>(sb.elbow * K + modulo(sb.cell + dk, K))];
          if (a >= 0) consider(a, sb);
        }
      } else {
        for (int a = 0; a < static_cast<int>(A.states.size()); ++a) consider(a, sb);
      }
      g.begin.push_back(static_cast<int>(g.from.size()));
    }
  }
  out.seconds_grid = since(t_start);
  // dynamic programming
  const auto t_dp = std::chrono::steady_clock::now();
  control.report({"dp", "dynamic programming", periodic ? "the cheapest cycle" : "the cheapest path", 0.0,
                  std::numeric_limits<double>::quiet_NaN(), since(t_start)});
  const auto size_of = [&](int i) { return slices[static_cast<size_t>(i)].states.size(); };
  std::vector<std::vector<int>> parent(static_cast<size_t>(T));
  // the free cost-to-go from every state to any state of the last slice (the periodic search's bound)
  std::vector<std::vector<double>> to_go(static_cast<size_t>(T));
  if (periodic) {
    to_go.back().assign(size_of(T - 1), 0.0);
    for (int j = T - 2; j >= 0; --j) {
      auto& G = to_go[static_cast<size_t>(j)];
      G.assign(size_of(j), kInf);
      const Gap& g = gaps[static_cast<size_t>(j)];
      const auto& next = to_go[static_cast<size_t>(j + 1)];
      for (size_t b = 0; b < size_of(j + 1); ++b)
        for (int e = g.begin[b]; e < g.begin[b + 1]; ++e)
          G[static_cast<size_t>(g.from[static_cast<size_t>(e)])] =
              std::min(G[static_cast<size_t>(g.from[static_cast<size_t>(e)])], g.cost[static_cast<size_t>(e)] + next[b]);
    }
  }
  std::vector<double> V, next;
  // from one start (or every start, -1); false when abandoned because no path can cost less than `bound`
  const auto run = [&](int start, bool keep, double bound) {
    V.assign(size_of(0), start < 0 ? 0.0 : kInf);
    if (start >= 0) V[static_cast<size_t>(start)] = 0.0;
    for (int j = 0; j + 1 < T; ++j) {
      const Gap& g = gaps[static_cast<size_t>(j)];
      next.assign(size_of(j + 1), kInf);
      if (keep) parent[static_cast<size_t>(j + 1)].assign(size_of(j + 1), -1);
      double least = kInf;
      for (size_t b = 0; b < size_of(j + 1); ++b) {
        for (int e = g.begin[b]; e < g.begin[b + 1]; ++e) {
          const double v = V[static_cast<size_t>(g.from[static_cast<size_t>(e)])] + g.cost[static_cast<size_t>(e)];
          if (v < next[b]) {
            next[b] = v;
            if (keep) parent[static_cast<size_t>(j + 1)][b] = g.from[static_cast<size_t>(e)];
          }
        }
        if (periodic) least = std::min(least, next[b] + to_go[static_cast<size_t>(j + 1)][b]);
      }
      V.swap(next);
      if (periodic && !(least < bound)) return false;
    }
    return true;
  };
  int best_start = -1, best_end = -1;
  double best = kInf;
  if (periodic) {
    std::vector<int> order(size_of(0));
    std::iota(order.begin(), order.end(), 0);
    const auto& G0 = to_go.front();
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return G0[static_cast<size_t>(a)] < G0[static_cast<size_t>(b)]; });
    int tried = 0;
    for (const int a : order) {
      if (!(G0[static_cast<size_t>(a)] < best)) break;  // no cycle from here on can cost less
      if (stop.should_stop()) return finish_stopped();
      if (++tried % 20 == 0)
        control.report({"dp", "dynamic programming", std::to_string(tried) + " starts of the cheapest cycle tried", static_cast<double>(tried),
                        static_cast<double>(order.size()), since(t_start)});
      if (run(a, false, best) && V[static_cast<size_t>(a)] < best) best = V[static_cast<size_t>(a)], best_start = a;
    }
    if (best_start >= 0) {
      (void)run(best_start, true, kInf);
      best_end = best_start;
    }
  } else {
    (void)run(-1, true, kInf);
    for (size_t b = 0; b < V.size(); ++b)
      if (V[b] < best) best = V[b], best_end = static_cast<int>(b);
  }
  if (best_end < 0)
    throw InvalidInput(std::string("dp: no grid path ") + (periodic ? "returns to its start" : "joins the task ends") +
                       " (raise dp.max_joint_step or dp.times, or lower dp.spacing)");
  out.grid_cost = best;
  out.grid_path.resize(static_cast<size_t>(T));
  for (int j = T - 1, b = best_end; j >= 0; --j) {
    instant::PathSample& s = out.grid_path[static_cast<size_t>(j)];
    s.t = slices[static_cast<size_t>(j)].t;
    s.q = slices[static_cast<size_t>(j)].states[static_cast<size_t>(b)].q;
    if (j > 0) b = parent[static_cast<size_t>(j)][static_cast<size_t>(b)];
  }
  for (size_t k = 1; k < out.grid_path.size(); ++k)  // the kinematic angles continued from the sample before
    for (int i = 0; i < np; ++i) {
      const double prev = out.grid_path[k - 1].q[i];
      out.grid_path[k].q[i] = prev + std::remainder(out.grid_path[k].q[i] - prev, kTwoPi);
    }
  if (periodic) {  // the start turned by the cycle's whole turns, exactly
    JointVector q = out.grid_path.front().q;
    for (int i = 0; i < np; ++i) q[i] += kTwoPi * std::round((out.grid_path.back().q[i] - q[i]) / kTwoPi);
    out.grid_path.back().q = q;
  }
  for (auto& s : out.grid_path) rikc::actuator_map(chain, s.q, s.phi);
  out.seconds_dp = since(t_dp);
  // the deformation (Sec. 3.6), as for the multi-start's seeds
  const auto t_def = std::chrono::steady_clock::now();
  control.report({"dp", "deformation", "the grid path (grid cost " + std::to_string(out.grid_cost) + ")", 0.0,
                  std::numeric_limits<double>::quiet_NaN(), since(t_start)});
  const auto r = deform::deform_path(chain, task, out.grid_path, deform, stop);
  out.terminated = r.status == deform::DeformStatus::kTerminated;
  out.deformed = r.converged && std::isfinite(r.cost);
  if (out.deformed) {
    out.cost = r.cost;
    out.path = r.path;
  }
  // the class in words: the elbow pose and the whole turns of every joint
  const auto& path = out.deformed ? out.path : out.grid_path;
  TaskVector xs;
  task.evaluate(0.0, xs);
  const auto pose = manifolds.elbow_of(Vector2(xs[0], xs[1]), Eigen::Vector3d(path.front().q[0], path.front().q[1], path.front().q[2]), 1e-4);
  out.route = "elbow " + (pose ? arms::to_string(*pose) : std::string("?")) + ", turns";
  for (int i = 0; i < np; ++i) out.route += " " + std::to_string(static_cast<int>(std::lround((path.back().q[i] - path.front().q[i]) / kTwoPi)));
  out.seconds_deformation = since(t_def);
  out.seconds_total = since(t_start);
  return out;
}

}  // namespace bb::global
