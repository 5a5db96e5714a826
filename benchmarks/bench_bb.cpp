// Google Benchmark of the bb-algorithm's stages. On the 12-crossing task (4,556,250 classes): Step 1
// (coregular values, node self-motion paths, the roadmap), the count by traversal, and the
// best-first route queue (routes taken per second, random edge weights), so that the work of Step 5
// can be seen to grow with the classes taken, not with the classes that exist. On the four-crossing
// task (5 sub-tasks, Steps 2-3 done once outside the timing): Step 3 of one sub-task (its classes'
// deformations), one window bound (3 sub-tasks, computed afresh) and one complete deformation of
// the cheapest route (issue 15: where a solve's time goes, stage by stage). On the 3R-VSA cranks
// (Sec. 4.6, gamma = 2 and 10): the DP seed of a route (rikc_route_dp.hpp, Step 5 of the Ch. 4
// solve), per route, against the complete deformation it seeds.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <memory>
#include <random>

#include "arms/planar_3r_vsa/rikc_coregular_values.hpp"
#include "arms/planar_3r_vsa/rikc_joint_limit_bifurcations.hpp"
#include "global/rikc_route_dp.hpp"
#include "global/rikc_route_solver.hpp"
#include "global/route_joiner.hpp"
#include "global/route_search.hpp"
#include "global/solver.hpp"
#include "global/window_bounds.hpp"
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

// Steps 1-3 of the four-crossing task, once: what the stage benchmarks start from
struct FourCrossings {
  io::Config config = io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/ch3_four_crossings.yaml");
  arms::PlanarThreeRBifurcations model{*config.chain, config.task->space()};
  roadmap::Roadmap roadmap = roadmap::build_roadmap(*config.chain, *config.task, model);
  global::GlobalProblem problem{*config.chain, *config.task, model, roadmap, config.bb.deform.criterion};
  std::vector<std::vector<global::SubtaskClassData>> classes;
  global::SubtaskSearchStats stats;
  deform::DeformOptions complete = global::complete_deform_options(config.bb.deform, roadmap, config.bb.complete_nodes_per_subtask);
  FourCrossings() {
    for (int k = 0; k < problem.subtasks(); ++k) {
      classes.push_back(global::seed_subtask(problem, k, config.bb.subtask, stats));
      global::deform_subtask(problem, k, classes.back(), config.bb.subtask, config.bb.deform, stats);
    }
  }
  double weight(const global::RoadmapEdge& e) const {
    for (const auto& c : classes[static_cast<size_t>(roadmap.graph->graph()[e].subtask)])
      if (c.edge == e) return c.lower_bound();
    return 0.0;
  }
  std::vector<global::RoadmapEdge> cheapest_route() {
    global::RouteQueue q(*roadmap.graph, [this](const global::RoadmapEdge& e) { return weight(e); });
    std::vector<global::RoadmapEdge> route;
    double lb = 0.0;
    q.next(route, lb);
    return route;
  }
};

FourCrossings& four_crossings() {
  static FourCrossings f;
  return f;
}

void BM_SubtaskDeformation(benchmark::State& state) {  // Step 3 of sub-task 2 (a C sub-task)
  auto& f = four_crossings();
  const int k = 2;
  long deformations = 0;
  for (auto _ : state) {
    auto classes = f.classes[static_cast<size_t>(k)];
    for (auto& c : classes) c.optima.clear(), c.left = false;
    global::SubtaskSearchStats stats;
    global::deform_subtask(f.problem, k, classes, f.config.bb.subtask, f.config.bb.deform, stats);
    deformations = stats.deformations;
    double sum = 0.0;
    for (const auto& c : classes)
      for (const auto& o : c.optima) sum += o.cost;
    state.counters["optima_cost_sum"] = sum;
    char label[64];
    std::snprintf(label, sizeof label, "optima cost sum %.12g", sum);
    state.SetLabel(label);
  }
  state.counters["deformations"] = static_cast<double>(deformations);
  state.counters["classes"] = static_cast<double>(f.classes[static_cast<size_t>(k)].size());
}

void BM_WindowBound(benchmark::State& state) {  // the windows of the cheapest route, afresh
  auto& f = four_crossings();
  const auto route = f.cheapest_route();
  global::RouteJoiner joiner(f.problem, f.classes);
  double bound = 0.0;
  long windows = 0;
  for (auto _ : state) {
    global::WindowBounds w(f.problem, joiner, 3, f.complete, [&](const global::RoadmapEdge& e) { return f.weight(e); },
                           f.config.bb.join_fraction, f.config.bb.optimum_tolerance);
    bound = w.route_bound(route, std::numeric_limits<double>::infinity());
    windows = w.computed();
  }
  state.counters["bound"] = bound;
  state.counters["windows"] = static_cast<double>(windows);
}

void BM_CompleteDeformation(benchmark::State& state) {  // the cheapest route's joined initial path
  auto& f = four_crossings();
  const auto route = f.cheapest_route();
  global::RouteJoiner joiner(f.problem, f.classes);
  auto initial = joiner.join_all(route, f.config.bb.join_fraction);
  if (!initial) initial = joiner.sweep_chain(route);  // as Step 4 does
  for (int parity = 0; parity < 2 && !initial; ++parity) initial = joiner.build(route, parity, 0).path;
  if (!initial) {
    state.SkipWithError("no joined initial path");
    return;
  }
  deform::DeformOutcome r;
  for (auto _ : state) r = deform::deform_path(*f.config.chain, *f.config.task, *initial, f.complete);
  state.counters["cost"] = r.cost;
  state.counters["nodes"] = r.nodes;
  state.counters["refinements"] = r.refinements;
  state.counters["recentrings"] = r.recentrings;
  state.counters["optimiser_s"] = r.optimizer_seconds;
}

}  // namespace

// The crank's roadmap and cyclic routes, built once per gamma (outside the timing)
struct CrankRoutes {
  io::Config config;
  std::unique_ptr<arms::RikcSelfMotionManifolds> manifolds;
  arms::RikcRoadmap roadmap;
  std::vector<arms::RikcRoute> routes;
  std::vector<double> events, nodes;
};
const CrankRoutes& crank(int gamma) {
  static std::map<int, CrankRoutes> cache;
  auto it = cache.find(gamma);
  if (it != cache.end()) return it->second;
  CrankRoutes c;
  c.config = io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/ch4_crank_gamma" + std::to_string(gamma) + ".yaml");
  c.manifolds = std::make_unique<arms::RikcSelfMotionManifolds>(*c.config.chain);
  const auto values = arms::rikc_coregular_values(*c.manifolds, *c.config.task);
  const auto limits = arms::rikc_joint_limit_bifurcations(*c.manifolds, *c.config.task, values);
  c.roadmap = arms::rikc_roadmap(*c.manifolds, *c.config.task, values, limits);
  c.routes = arms::rikc_routes(c.roadmap, true, 100000).routes;
  c.events = arms::rikc_event_times(c.roadmap);
  c.nodes = global::rikc_node_times(c.events, 25, 1e-3);
  return cache.emplace(gamma, std::move(c)).first->second;
}

void BM_RikcRouteDpSeed(benchmark::State& state) {  // every cyclic route's DP seed, per route
  const CrankRoutes& c = crank(static_cast<int>(state.range(0)));
  size_t r = 0;
  for (auto _ : state) {
    const auto seed = global::rikc_route_dp_seed(*c.manifolds, *c.config.task, c.roadmap, c.routes[r], rikc::Criterion::kActuatorVelocity,
                                                 true, c.events, c.nodes);
    benchmark::DoNotOptimize(seed.cost);
    r = (r + 1) % c.routes.size();
  }
  state.counters["routes"] = static_cast<double>(c.routes.size());
}

BENCHMARK(BM_RikcRouteDpSeed)->Arg(2)->Arg(10)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SubtaskDeformation)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WindowBound)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CompleteDeformation)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildRoadmap)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RouteQueue)->Arg(1000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
