// Google Benchmark of the path deformation (Sec. 3.6) on the quarter turn of the Ch. 3 arm
// (W-sheet 4, fixed ends, 21 nodes): each iteration times the instantaneous planner and the
// deformation of its path in the same run, so the ratio deformation / instantaneous (thesis:
// about 250) is measured on one machine state; and the reduced method with Ipopt and NLopt against
// the full-space method.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "deform/block_kkt_factorisation.hpp"
#include "deform/full_space_deformation.hpp"
#include "deform/ldl_linear_solver.hpp"
#include "deform/path_deformer.hpp"
#include "rikc/thesis_models.hpp"
#include "arms/planar_3r/four_bar_self_motion.hpp"

namespace {

using namespace bb;

rikc::TaskManipulationPath quarter_turn() {
  return rikc::TaskManipulationPath(rikc::TaskSpace{rikc::TaskKind::kParticlePlanar, false},
                                    std::make_shared<rikc::CircleMotion>(Vector2(0.0, 0.0), 0.7, 0.0, 0.25), nullptr);
}

JointVector start() {
  const arms::FourBarSelfMotion analytic(0.4, 1.0 / 3.0, 4.0 / 15.0, Vector2(0.7, 0.0));
  JointVector q(3);
  q = analytic.configuration(0, 1.0);
  return q;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void BM_DeformationOverInstantaneous(benchmark::State& state) {
  const rikc::PlanarChain chain = rikc::chapter3_arm();
  const auto task = quarter_turn();
  deform::DeformOptions o;
  o.boundary = deform::PathBoundary::kFixed;
  o.optimizer = static_cast<deform::Optimizer>(state.range(0));
  o.ipopt.exact_hessian = state.range(1) != 0;
  double t_inst = 0.0, t_def = 0.0, cost = 0.0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    instant::InstantaneousPlanner planner(chain, task, {});
    const auto initial = planner.plan(start());
    t_inst += seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    const auto r = deform::deform_path(chain, task, initial.samples, o);
    t_def += seconds_since(t0);
    cost = r.cost;
  }
  state.counters["ratio"] = t_def / t_inst;
  state.counters["cost"] = cost;
  state.SetLabel(std::string(deform::to_string(o.optimizer)) +
                 (o.optimizer == deform::Optimizer::kIpopt ? (o.ipopt.exact_hessian ? " exact Hessian" : " limited-memory") : ""));
}

void BM_FullSpaceDeformation(benchmark::State& state) {
  const rikc::PlanarChain chain = rikc::chapter3_arm();
  const auto task = quarter_turn();
  instant::InstantaneousPlanner planner(chain, task, {});
  const auto initial = planner.plan(start());
  const deform::PathNodes nodes = deform::discretise_initial_path(chain, task, initial.samples, 21);
  const std::vector<double>& times = nodes.times;
  const Eigen::MatrixXd& Y = nodes.configurations;
  const rikc::Criterion criterion = rikc::Criterion::kActuatorVelocity;
  double cost = 0.0;
  for (auto _ : state) cost = deform::deform_full_space(chain, criterion, task, times, Y, deform::PathBoundary::kFixed).cost;
  state.counters["cost"] = cost;
}

// The optimiser's cost against the node count k (issue 15): the quarter turn with fixed ends at
// k = 50, 200, 800 nodes, one round (no refinement or re-centring), the sparse form (banded
// Hessian, O(k) per iteration) against the dense one (O(k^3); not run at 800). Counters: the
// seconds inside Ipopt (and per iteration: the linear part; the iteration count is the problem's)
// and outside it (tracing k self-motion paths, the mesh), and the cost.
void BM_DeformationNodeCount(benchmark::State& state) {
  const rikc::PlanarChain chain = rikc::chapter3_arm();
  const auto task = quarter_turn();
  instant::InstantaneousPlanner planner(chain, task, {});
  const auto initial = planner.plan(start());
  deform::DeformOptions o;
  o.boundary = deform::PathBoundary::kFixed;
  o.nodes = static_cast<int>(state.range(0));
  o.max_refinements = 0;
  o.max_recentrings = 0;
  o.ipopt.form = state.range(1) != 0 ? deform::DeformationForm::kSparse : deform::DeformationForm::kDense;
  o.ipopt.linear_solver = state.range(2) != 0 ? deform::LinearSolver::kLdl : deform::LinearSolver::kMumps;
  double optimiser = 0.0, total = 0.0, cost = 0.0;
  int iterations = 0;
  const long mumps_before = deform::ldl_ma27::block_fallbacks();
  for (auto _ : state) {
    const auto r = deform::deform_path(chain, task, initial.samples, o);
    optimiser += r.optimizer_seconds;
    iterations = r.iterations;
    total += r.seconds;
    cost = r.cost;
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["optimiser_s"] = optimiser / n;
  state.counters["other_s"] = (total - optimiser) / n;
  state.counters["cost"] = cost;
  state.counters["iterations"] = iterations;
  state.counters["ms_per_iteration"] = 1e3 * optimiser / n / std::max(1, iterations);
  state.counters["mumps_after_block"] = static_cast<double>(deform::ldl_ma27::block_fallbacks() - mumps_before);
  state.SetLabel(std::string(state.range(1) != 0 ? "sparse" : "dense") + (state.range(2) != 0 ? ", ldl" : ", mumps"));
}

// nodes, sparse form (1) or dense (0), the toolkit's factorisations (1: the block LDL^T for the
// sparse form, the LDL^T for the dense) or MUMPS (0)
BENCHMARK(BM_DeformationNodeCount)
    ->Args({50, 1, 1})
    ->Args({200, 1, 1})
    ->Args({800, 1, 1})
    ->Args({50, 1, 0})
    ->Args({200, 1, 0})
    ->Args({800, 1, 0})
    ->Args({50, 0, 1})
    ->Args({200, 0, 1})
    ->Unit(benchmark::kMillisecond);

// One factorisation and one solve of the block LDL^T on a chain of knots as the sparse form has
// them (a node position, 3 knot second derivatives, 3 spline equations per knot; groups coupled to
// their neighbours), at 31 and 157 knots (a window's and ch3_general's complete deformation's)
void BM_BlockKktFactorisation(benchmark::State& state) {
  const int knots = static_cast<int>(state.range(0)), nc = 3, size = 1 + 2 * nc, n = knots * size;
  std::vector<int> group(static_cast<size_t>(n)), irn, icn;
  std::vector<double> a;
  for (int i = 0; i < n; ++i) group[static_cast<size_t>(i)] = i / size;
  auto constraint = [&](int i) { return i % size > nc; };
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - 2 * size + 1); j <= i; ++j) {
      if (constraint(i) && constraint(j) && i != j) continue;
      irn.push_back(i + 1), icn.push_back(j + 1);
      a.push_back(i == j ? (constraint(i) ? 0.0 : 2.0 + 0.01 * (i % 7)) : 0.05 * std::sin(0.37 * i + 1.3 * j));
    }
  deform::BlockKktFactorisation f;
  if (!f.analyse(group, n, static_cast<int>(a.size()), irn.data(), icn.data(), nullptr)) {
    state.SkipWithError("analysis");
    return;
  }
  std::vector<double> factors(f.factor_doubles()), rhs(static_cast<size_t>(n)), work(2 * static_cast<size_t>(n));
  std::vector<int> pivots(f.factor_ints());
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.factorise(a.data(), factors.data(), pivots.data()));
    std::fill(rhs.begin(), rhs.end(), 1.0);
    f.solve(factors.data(), pivots.data(), rhs.data(), work.data());
    benchmark::DoNotOptimize(rhs.data());
  }
  state.counters["rows"] = n;
}
BENCHMARK(BM_BlockKktFactorisation)->Arg(31)->Arg(157)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DeformationOverInstantaneous)
    ->Args({0, 1})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FullSpaceDeformation)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
