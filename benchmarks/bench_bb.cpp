// Google Benchmark of the bb-algorithm's bookkeeping on the 12-crossing task (4,556,250 classes):
// Step 1 (coregular values, node self-motion paths, the roadmap), the count by traversal, and the
// best-first route queue (routes taken per second, random edge weights), so that the work of Step 5
// can be seen to grow with the classes taken, not with the classes that exist.
#include <benchmark/benchmark.h>

#include <map>
#include <random>

#include "global/route_search.hpp"
#include "io/config.hpp"
#include "arms/planar_3r/planar_three_r_bifurcations.hpp"

namespace {

using namespace bb;

const io::Config& general() {
  static const io::Config c = io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/ch3_general.yaml");
  return c;
}

void BM_BuildRoadmap(benchmark::State& state) {
  const auto& c = general();
  const arms::PlanarThreeRBifurcations model(*c.chain, c.task->space());
  for (auto _ : state) {
    const auto r = roadmap::build_roadmap(*c.chain, *c.task, model);
    benchmark::DoNotOptimize(r.graph->count_classes_by_formula());
  }
}

void BM_RouteQueue(benchmark::State& state) {
  const auto& c = general();
  const arms::PlanarThreeRBifurcations model(*c.chain, c.task->space());
  const auto r = roadmap::build_roadmap(*c.chain, *c.task, model);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.5, 5.0);
  std::map<global::RoadmapEdge, double> w;
  for (const auto e : boost::make_iterator_range(boost::edges(r.graph->graph()))) w[e] = u(rng);
  const long routes = state.range(0);
  for (auto _ : state) {
    global::RouteQueue q(*r.graph, [&](const global::RoadmapEdge& e) { return w.at(e); });
    std::vector<global::RoadmapEdge> route;
    double lb = 0.0;
    for (long i = 0; i < routes && q.next(route, lb); ++i) benchmark::DoNotOptimize(lb);
  }
  state.counters["routes/s"] = benchmark::Counter(static_cast<double>(routes * static_cast<long>(state.iterations())), benchmark::Counter::kIsRate);
  state.counters["traversal_count"] = static_cast<double>(r.graph->count_classes_by_traversal());
}

}  // namespace

BENCHMARK(BM_BuildRoadmap)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RouteQueue)->Arg(1000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
