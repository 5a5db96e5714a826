// Google Benchmark of the instantaneous planner: the per-step kernel (one admissible velocity, the
// SNS included), the maps it calls, and complete Ch. 2 paths, with heap allocations counted per
// step (target: none) and time per step.
#include <benchmark/benchmark.h>


#include "common/allocation_counter.hpp"
#include "common/thesis_runs.hpp"
#include "rikc/forward_map.hpp"



namespace {

using namespace bb;

const testing::ThesisRun& run(int index) {
  static const auto runs = testing::chapter2_runs();
  return runs[static_cast<size_t>(index)];
}

void set_label(benchmark::State& state, int index) { state.SetLabel(run(index).name); }

void BM_ForwardMapAndJacobian(benchmark::State& state) {
  const auto& r = run(static_cast<int>(state.range(0)));
  const auto start = instant::project_onto_task(r.chain, r.task, 0.0, r.printed_start);
  TaskVector x;
  TaskJacobian J;
  const long before = testing::allocations();
  for (auto _ : state) {
    rikc::forward_map(r.chain, r.task.space(), start.q, x, &J);
    benchmark::DoNotOptimize(J.data());
  }
  state.counters["allocs_per_call"] =
      benchmark::Counter(static_cast<double>(testing::allocations() - before) / static_cast<double>(state.iterations()));
  set_label(state, static_cast<int>(state.range(0)));
}

// One step's kernel: maps, W, task velocity, SNS with bounds (2.9).
void BM_AdmissibleVelocity(benchmark::State& state) {
  const auto& r = run(static_cast<int>(state.range(0)));
  const auto start = instant::project_onto_task(r.chain, r.task, 0.0, r.printed_start);
  instant::InstantaneousOptions o;
  o.criterion = r.criterion;
  instant::InstantaneousPlanner planner(r.chain, r.task, o);
  JointVector qdot;
  const long before = testing::allocations();
  for (auto _ : state) {
    benchmark::DoNotOptimize(planner.admissible_velocity(0.0, start.q, 1e-3, qdot));
  }
  state.counters["allocs_per_call"] =
      benchmark::Counter(static_cast<double>(testing::allocations() - before) / static_cast<double>(state.iterations()));
  set_label(state, static_cast<int>(state.range(0)));
}

// A complete path (Figs. 2.5-2.9): time per path and per step, allocations per step.
void BM_CompletePath(benchmark::State& state) {
  const auto& r = run(static_cast<int>(state.range(0)));
  const auto start = instant::project_onto_task(r.chain, r.task, 0.0, r.printed_start);
  instant::InstantaneousOptions o;
  o.criterion = r.criterion;
  instant::InstantaneousPlanner planner(r.chain, r.task, o);
  long steps = 0, allocations = 0;
  for (auto _ : state) {
    const long before = testing::allocations();
    const auto result = planner.plan(start.q);
    allocations += testing::allocations() - before;
    steps += result.accepted_steps + result.rejected_steps;
    benchmark::DoNotOptimize(result.cost);
  }
  state.counters["steps"] = benchmark::Counter(static_cast<double>(steps) / static_cast<double>(state.iterations()));
  state.counters["time_per_step"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate |
                                                                                       benchmark::Counter::kInvert);
  state.counters["allocs_per_path"] =
      benchmark::Counter(static_cast<double>(allocations) / static_cast<double>(state.iterations()));
  set_label(state, static_cast<int>(state.range(0)));
}

// 0: 3R push, 1: 3R pull, 2: 5R particle, 3: 5R general actuator, 4: 5R general joint
BENCHMARK(BM_ForwardMapAndJacobian)->Arg(0)->Arg(3);
BENCHMARK(BM_AdmissibleVelocity)->Arg(0)->Arg(2)->Arg(3)->Arg(4);
BENCHMARK(BM_CompletePath)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Arg(4)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
