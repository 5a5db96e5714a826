// Google Benchmark of the Ch. 3 instruments: tracing one closed self-motion manifold of the Ch. 3
// arm, one open feasible self-motion path of the 3R-VSA crank, and one bi-directional path.
#include <benchmark/benchmark.h>

#include "instant/bidirectional_planner.hpp"
#include "io/config.hpp"
#include "selfmotion/self_motion_tracer.hpp"

namespace {

using namespace bb;

io::Config config(const char* name) { return io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/" + name); }

void BM_TraceClosedManifold(benchmark::State& state) {
  const io::Config c = config("ch3_task1.yaml");
  selfmotion::SelfMotionTracer tracer(*c.chain, c.task->space(), {.criterion = c.planner.criterion});
  TaskVector x;
  c.task->evaluate(0.0, x);
  const auto start = instant::project_onto_task(*c.chain, *c.task, 0.0, *c.start, c.projection);
  size_t samples = 0;
  for (auto _ : state) {
    const auto path = tracer.trace(x, start.q);
    samples = path.sample_count();
    benchmark::DoNotOptimize(path.length());
  }
  state.counters["samples"] = static_cast<double>(samples);
}

void BM_TraceOpenCrankPath(benchmark::State& state) {
  const io::Config c = config("ch4_crank_gamma2.yaml");
  selfmotion::SelfMotionTracer tracer(*c.chain, c.task->space(), {.criterion = c.planner.criterion});
  TaskVector x;
  c.task->evaluate(0.0, x);
  const auto start = instant::project_onto_task(*c.chain, *c.task, 0.0, *c.start, c.projection);
  for (auto _ : state) benchmark::DoNotOptimize(tracer.trace(x, start.q).length());
}

void BM_BidirectionalPath(benchmark::State& state) {
  const io::Config c = config("ch3_task1.yaml");
  const auto a = instant::project_onto_task(*c.chain, *c.task, 0.0, *c.start, c.projection);
  JointVector b(3);
  b << 0.93, -1.12, -2.92;
  const auto end = instant::project_onto_task(*c.chain, *c.task, 1.0, b, c.projection);
  JointVector v(3);
  v << 1.0, -1.0, -1.5;
  const auto via = instant::project_onto_task(*c.chain, *c.task, 0.5, v, c.projection);
  instant::BidirectionalPlanner planner(*c.chain, *c.task, {.criterion = c.planner.criterion});
  for (auto _ : state) benchmark::DoNotOptimize(planner.connect_via(0.0, a.q, 0.5, via.q, 1.0, end.q).cost);
}

BENCHMARK(BM_TraceClosedManifold)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TraceOpenCrankPath)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BidirectionalPath)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
