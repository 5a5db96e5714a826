// The bb-algorithm (Sec. 3.3) and its baselines on the small tasks of Sec. 3.7.2: the sweep seeds
// every class of Task 3's C1 roadmap (Table 3.2); on Task 2 every class is deformed, two local optima
// share a class (Fig. 3.12), every lower bound holds, and neither baseline beats the bb-algorithm;
// on the four-crossing task the window bounds cull classes the sub-task bounds leave, hold, and lose
// no optimum; fixed ends on Task 1 and periodic ends on a circle give certified optima that keep
// their boundary conditions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <memory>
#include <random>
#include <set>

#include "global/solver.hpp"
#include "global/dynamic_programming.hpp"
#include "global/joint_path.hpp"
#include "global/multistart.hpp"
#include "global/route_joiner.hpp"
#include "global/route_search.hpp"
#include "global/subtask_classes.hpp"
#include "global/rikc_step_cost.hpp"
#include "global/window_bounds.hpp"
#include "io/config.hpp"
#include "rikc/forward_map.hpp"
#include "sweep/task_family.hpp"
#include <yaml-cpp/yaml.h>
#include "arms/planar_3r/planar_three_r_bifurcations.hpp"

namespace bb::global {
namespace {

io::Config load(const std::string& name) {
  return io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/" + name + ".yaml");
}

TEST(RouteQueue, PopsEveryRouteOnceInIncreasingLowerBound) {
  std::vector<roadmap::SubtaskPlacement> s;
  for (const auto& [kind, w] : std::vector<std::pair<roadmap::SubtaskKind, int>>{
           {roadmap::SubtaskKind::kStart, 1}, {roadmap::SubtaskKind::kCoregular, 2}, {roadmap::SubtaskKind::kCoregular, 1},
           {roadmap::SubtaskKind::kTerminal, 1}}) {
    auto r = roadmap::make_subtask_roadmap(kind, w);
    std::vector<int> a(static_cast<size_t>(r.start_nodes)), b(static_cast<size_t>(r.end_nodes));
    for (size_t i = 0; i < a.size(); ++i) a[i] = static_cast<int>(i);
    for (size_t i = 0; i < b.size(); ++i) b[i] = static_cast<int>(i);
    s.push_back({r, a, b});
  }
  const roadmap::BifurcationBranchRoadmap g(s, {0.0, 0.25, 0.5, 0.75, 1.0});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::map<RoadmapEdge, double> w;
  for (const auto e : boost::make_iterator_range(boost::edges(g.graph()))) w[e] = u(rng);
  RouteQueue q(g, [&](const RoadmapEdge& e) { return w.at(e); });
  std::vector<RoadmapEdge> route;
  double lb = 0.0, previous = -1.0;
  std::set<std::vector<RoadmapEdge>> seen;
  while (q.next(route, lb)) {
    ASSERT_EQ(route.size(), 4u);
    double sum = 0.0;
    for (const auto& e : route) sum += w.at(e);
    EXPECT_NEAR(lb, sum, 1e-12);
    EXPECT_GE(lb, previous - 1e-12);
    previous = lb;
    EXPECT_TRUE(seen.insert(route).second);
  }
  EXPECT_EQ(seen.size(), g.count_classes_by_traversal());  // 2 * 3 * 5 = 30
  EXPECT_EQ(seen.size(), 30u);
  // routes given back (Step 5's look-ahead) come next in the order taken, then the rest as before
  RouteQueue full(g, [&](const RoadmapEdge& e) { return w.at(e); }), again(g, [&](const RoadmapEdge& e) { return w.at(e); });
  std::vector<std::pair<std::vector<RoadmapEdge>, double>> order, taken;
  while (full.next(route, lb)) order.emplace_back(route, lb);
  for (int i = 0; i < 7; ++i) {
    ASSERT_TRUE(again.next(route, lb));
    taken.emplace_back(route, lb);
  }
  again.give_back({taken.begin() + 3, taken.end()});  // the last four
  EXPECT_EQ(again.taken(), 3);
  EXPECT_EQ(again.peek_lower_bound(), order[3].second);
  bool twice = false;
  for (size_t i = 3; i < order.size(); ++i) {
    ASSERT_TRUE(again.next(route, lb)) << i;
    EXPECT_EQ(route, order[i].first) << i;
    EXPECT_EQ(lb, order[i].second) << i;
    if (i == 4 && !twice) {  // taken from those given back, and given back again
      again.give_back({{route, lb}});
      twice = true;
      --i;
    }
  }
  EXPECT_FALSE(again.next(route, lb));
  EXPECT_EQ(again.taken(), 30);
}

// The piece of a sampled path over [t0, t1], the bound repair's seed: the samples inside, and the
// path's linear interpolation at ends it has no sample at (exact at a sample)
TEST(PieceOf, KeepsTheSamplesInsideAndInterpolatesTheEnds) {
  Samples path;
  for (int i = 0; i <= 10; ++i) {
    instant::PathSample s;
    s.t = 0.1 * i;
    s.q = JointVector::Constant(3, 2.0 * s.t);
    path.push_back(s);
  }
  const Samples piece = piece_of(path, 0.25, 0.6);
  ASSERT_EQ(piece.size(), 5u);  // 0.25 (interpolated), 0.3, 0.4, 0.5, 0.6
  EXPECT_DOUBLE_EQ(piece.front().t, 0.25);
  EXPECT_NEAR(piece.front().q[1], 0.5, 1e-15);
  EXPECT_NEAR(piece.back().t, 0.6, 1e-12);
  for (size_t i = 1; i < piece.size(); ++i) EXPECT_GT(piece[i].t, piece[i - 1].t);
  EXPECT_EQ(piece_of(path, 0.0, 1.0).size(), path.size());
  EXPECT_TRUE(piece_of({}, 0.0, 1.0).empty());
}

TEST(SweepSeeds, EveryClassOfTaskThreeIsReachedFromBothBranches) {
  const auto config = load("ch3_task3");
  const arms::PlanarThreeRBifurcations model(*config.chain, config.task->space());
  const auto rm = roadmap::build_roadmap(*config.chain, *config.task, model);
  ASSERT_EQ(rm.subtasks.size(), 1u);
  ASSERT_EQ(rm.graph->subtasks()[0].roadmap.label(), "C1");
  GlobalProblem p(*config.chain, *config.task, model, rm, config.planner.criterion);
  const auto& g = rm.graph->graph();
  int found = 0;
  for (int a = 0; a < 2; ++a) {
    const auto& start = rm.node_paths[0][static_cast<size_t>(a)];
    const JointVector qa = start.configuration(start.lower_bound() + 0.5 * start.length());
    for (const auto e : boost::make_iterator_range(boost::out_edges(rm.graph->vertex(0, a), g))) {
      const int b = g[boost::target(e, g)].branch;
      const auto& end = rm.node_paths[1][static_cast<size_t>(b)];
      const JointVector qb = end.configuration(end.lower_bound() + 0.5 * end.length());
      const auto path = sweep_subtask(p, 0, qa, qb, g[e].crossings);
      ASSERT_TRUE(path.has_value()) << "edge " << g[e].number;
      const auto c = p.classify(0, *path);
      EXPECT_EQ(c.from, a);
      EXPECT_EQ(c.to, b);
      EXPECT_EQ(c.crossings, g[e].crossings) << "edge " << g[e].number;
      EXPECT_LT(c.start_distance, 1e-6);
      EXPECT_LT(c.end_distance, 1e-5);
      ++found;
    }
  }
  EXPECT_EQ(found, 10);  // Table 3.2
}

// The connection self-motions are traced once per (sheet, landmark, time) and the sweeps planned
// once per argument list, and kept (session 21): the kept circle is the one the tracer traces,
// sample for sample, and every sweep asked for again, with its circles or itself kept, is the one a
// problem with nothing kept plans, to the bit
TEST(SweepSeeds, TheConnectionSelfMotionsAndTheSweepsAreKeptAndRepeatToTheBit) {
  const auto config = load("ch3_task3");
  const arms::PlanarThreeRBifurcations model(*config.chain, config.task->space());
  const auto rm = roadmap::build_roadmap(*config.chain, *config.task, model);
  GlobalProblem p(*config.chain, *config.task, model, rm, config.planner.criterion);
  const int sheet = p.subtask(0).sheet;
  const double t = 0.5 * (p.subtask(0).t0 + p.subtask(0).t1);
  TaskVector x;
  config.task->evaluate(t, x);
  const auto fresh = p.tracer.trace(x, model.connection_configuration(sheet, 0, x));
  const auto& kept = p.connection_self_motion(sheet, 0, t);
  EXPECT_EQ(p.connection_self_motions_traced(), 1);
  const auto kept_psi = kept.arc_lengths(), fresh_psi = fresh.arc_lengths();
  const auto kept_q = kept.configurations(), fresh_q = fresh.configurations();
  ASSERT_EQ(kept_psi.size(), fresh_psi.size());
  for (size_t i = 0; i < kept_psi.size(); ++i) {
    EXPECT_EQ(kept_psi[i], fresh_psi[i]);
    EXPECT_TRUE(kept_q[i] == fresh_q[i]) << "sample " << i;
  }
  EXPECT_EQ(&p.connection_self_motion(sheet, 0, t), &kept);
  EXPECT_EQ(p.connection_self_motions_traced(), 1);
  const auto same = [](const std::optional<Samples>& a, const std::optional<Samples>& b) {
    if (a.has_value() != b.has_value()) return false;
    if (!a) return true;
    if (a->size() != b->size()) return false;
    for (size_t i = 0; i < a->size(); ++i)
      if (!((*a)[i].t == (*b)[i].t && (*a)[i].q == (*b)[i].q && (*a)[i].phi == (*b)[i].phi &&
            (*a)[i].cost_rate == (*b)[i].cost_rate))
        return false;
    return true;
  };
  const auto& g = rm.graph->graph();
  int swept = 0;
  for (const double f : {0.3, 0.7}) {
    const auto& start = rm.node_paths[0][0];
    const JointVector qa = start.configuration(start.lower_bound() + f * start.length());
    for (const auto e : boost::make_iterator_range(boost::out_edges(rm.graph->vertex(0, 0), g))) {
      const auto& end = rm.node_paths[1][static_cast<size_t>(g[boost::target(e, g)].branch)];
      const JointVector qb = end.configuration(end.lower_bound() + (1.0 - f) * end.length());
      GlobalProblem nothing_kept(*config.chain, *config.task, model, rm, config.planner.criterion);
      const auto reference = sweep_subtask(nothing_kept, 0, qa, qb, g[e].crossings);
      const auto first = sweep_subtask(p, 0, qa, qb, g[e].crossings);  // the circles of the earlier edges kept
      const long traced = p.connection_self_motions_traced(), sweeps = p.sweeps_kept();
      const auto again = sweep_subtask(p, 0, qa, qb, g[e].crossings);  // the sweep itself kept
      EXPECT_EQ(p.connection_self_motions_traced(), traced) << "edge " << g[e].number << ": a circle traced again";
      EXPECT_EQ(p.sweeps_kept(), sweeps) << "edge " << g[e].number << ": planned again";
      EXPECT_TRUE(same(first, reference)) << "edge " << g[e].number << ", f = " << f;
      EXPECT_TRUE(same(again, reference)) << "edge " << g[e].number << ", f = " << f;
      swept += reference ? 1 : 0;
    }
  }
  EXPECT_EQ(swept, 10);  // Table 3.2: five classes leave branch 0, swept from two starts each
  EXPECT_EQ(p.sweeps_kept(), 10);
}

// sweep_arcs (session 18) measures what sweep_subtask would travel without planning it: on Task 3's
// C1 roadmap (one circle for both connection paths) it is finite exactly where the sweep exists,
// between 4 x 4 samples of the node paths for all 10 classes; the classes of one pair of nodes
// that differ by a whole turn ((0,0), (1,1), (-1,-1)) travel x, |x + L| and |x - L| (x the signed
// arc of the class without a turn, L the circle's length): the last two sum to 2L for every pair
// of samples (to rounding: the turn is added to the circle coordinate exactly), and the class
// without a turn travels least
TEST(SweepArcs, AWholeTurnMoreTravelsTheCircleOnceMore) {
  const auto config = load("ch3_task3");
  const arms::PlanarThreeRBifurcations model(*config.chain, config.task->space());
  const auto rm = roadmap::build_roadmap(*config.chain, *config.task, model);
  GlobalProblem p(*config.chain, *config.task, model, rm, config.planner.criterion);
  const auto& g = rm.graph->graph();
  int classes = 0, finite = 0;
  for (int a = 0; a < 2; ++a) {
    const auto qa = node_samples(rm.node_paths[0][static_cast<size_t>(a)], 4, 0.05);
    std::map<std::array<int, 2>, std::vector<std::vector<double>>> loops;  // the classes from a back to a
    for (const auto e : boost::make_iterator_range(boost::out_edges(rm.graph->vertex(0, a), g))) {
      const int b = g[boost::target(e, g)].branch;
      const auto qb = node_samples(rm.node_paths[1][static_cast<size_t>(b)], 4, 0.05);
      const auto arcs = sweep_arcs(p, 0, qa, qb, g[e].crossings);
      ++classes;
      for (size_t i = 0; i < qa.size(); ++i)
        for (size_t j = 0; j < qb.size(); ++j) {
          const bool swept = sweep_subtask(p, 0, qa[i], qb[j], g[e].crossings).has_value();
          EXPECT_EQ(std::isfinite(arcs[i][j]), swept) << "class " << g[e].number << ", samples " << i << ", " << j;
          finite += std::isfinite(arcs[i][j]) ? 1 : 0;
        }
      if (b == a) loops[g[e].crossings] = arcs;
    }
    ASSERT_EQ(loops.size(), 3u);
    const auto &x = loops.at({0, 0}), &up = loops.at({1, 1}), &down = loops.at({-1, -1});
    double two_l = -1.0;
    for (size_t i = 0; i < x.size(); ++i)
      for (size_t j = 0; j < x[i].size(); ++j) {
        if (!std::isfinite(x[i][j]) || !std::isfinite(up[i][j]) || !std::isfinite(down[i][j])) continue;
        if (two_l < 0) two_l = up[i][j] + down[i][j];
        EXPECT_NEAR(up[i][j] + down[i][j], two_l, 1e-9 * two_l) << "samples " << i << ", " << j;
        EXPECT_LT(x[i][j], std::min(up[i][j], down[i][j]));
      }
    EXPECT_GT(two_l, 0.0) << "no pair of samples swept in all three classes";
  }
  EXPECT_EQ(classes, 10);  // Table 3.2
  EXPECT_GT(finite, 50);   // most pairs sweep (measured: 110 of 160)
}

// A config of experiments/ with the bifurcation model of its arm (the model refers to the config's chain).
struct Experiment {
  explicit Experiment(const std::string& name)
      : config(load(name)), problem(io::make_problem(config)), model(*config.chain, config.task->space()) {}
  [[nodiscard]] SolveResult solve(const SolveOptions& o) const { return global::solve(problem, model, o); }
  /// The same arm and task with other end conditions.
  [[nodiscard]] SolveResult solve(const SolveOptions& o, const rikc::EndConditions& ends) const {
    return global::solve(rikc::Problem(problem.chain(), problem.task(), problem.criterion(), ends), model, o);
  }
  io::Config config;
  rikc::Problem problem;
  arms::PlanarThreeRBifurcations model;
};

// A fixture that solves one experiment once for all its tests; Derived names the experiment
// (kExperiment) and gives the options of the solve (options).
template <class Derived>
class SolvedOnce : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    task_ = std::make_unique<Experiment>(Derived::kExperiment);
    options_ = std::make_unique<SolveOptions>(Derived::options(*task_));
    result_ = std::make_unique<SolveResult>(task_->solve(*options_));
  }
  static void TearDownTestSuite() {
    result_.reset();
    options_.reset();
    task_.reset();
  }
  static inline std::unique_ptr<Experiment> task_;
  static inline std::unique_ptr<SolveOptions> options_;
  static inline std::unique_ptr<SolveResult> result_;
};

class TaskTwo : public SolvedOnce<TaskTwo> {
 public:
  static constexpr const char* kExperiment = "ch3_task2";
  static SolveOptions options(const Experiment& e) {
    SolveOptions o = e.config.bb;
    o.cull = false;  // deform every class: all local optima (Fig. 3.12)
    o.initial_paths_per_class = 4;
    return o;
  }
};

TEST_F(TaskTwo, EveryClassIsDeformedAndTwoOptimaShareAClass) {
  const SolveResult& r = *result_;
  EXPECT_EQ(r.homotopy_classes, 6u);  // S1 (2 routes) x C2 (3 per node) x T1
  EXPECT_EQ(r.homotopy_classes_traversal, 6u);
  EXPECT_EQ(r.deformed_classes, 6);
  EXPECT_EQ(r.initial_path_failures, 0);
  EXPECT_EQ(r.left_class, 0);
  EXPECT_EQ(r.unsearched_classes, 0);
  for (const auto& s : r.subtasks) EXPECT_EQ(s.with_optimum, s.classes) << s.label;
  std::map<std::string, int> per_class;
  for (const auto& o : r.local_optima) ++per_class[o.route];
  EXPECT_EQ(per_class.size(), 6u);  // an optimum in every class
  EXPECT_TRUE(std::any_of(per_class.begin(), per_class.end(), [](const auto& c) { return c.second >= 2; }))
      << "Fig. 3.12: two locally optimal paths in one class";
  EXPECT_TRUE(r.certified);
  EXPECT_DOUBLE_EQ(r.best_cost, r.local_optima.front().cost);
}

TEST_F(TaskTwo, LowerBoundsHold) {
  // the sum of free-end sub-task optima, and the window bound (here one window spans the whole task,
  // so it is the class optimum on other nodes, less the discretisation margin optimum_tolerance), is
  // below every complete path of the class (tolerance: the deformations converge to 1e-8 relative;
  // 1e-6 covers the quadrature of the two discretisations)
  for (const auto& o : result_->local_optima) EXPECT_LE(o.lower_bound, o.cost * (1 + 1e-6)) << o.route;
}

TEST_F(TaskTwo, NeitherBaselineBeatsTheBbAlgorithm) {
  MultistartOptions ms;
  ms.seeds = 8;
  const auto m = multistart(task_->problem, task_->config.bb, ms);
  ASSERT_GT(m.deformed, 0);
  EXPECT_GE(m.best_cost, result_->best_cost * (1 - 1e-6));
  EXPECT_LE(m.distinct_optima.size(), 8u);
  DpOptions dp;
  dp.times = 41;
  dp.spacing = 0.05;
  const auto d = dynamic_programming(task_->problem, task_->config.bb, dp);
  ASSERT_TRUE(d.deformed);
  EXPECT_GE(d.cost, result_->best_cost * (1 - 1e-6));
  EXPECT_LE(d.cost, d.grid_cost * (1 + 0.05));  // deforming the grid path does not make it worse (grid error ~ spacing^2)
}

// The first four crossings of the 12-crossing task (S1 C2 C1 C2 T1, 90 classes): the small case of
// what the window bounds do on experiments/ch3_general.yaml (where they cull 4,300 of 4,400 routes).
class FourCrossings : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    task_ = std::make_unique<Experiment>("ch3_four_crossings");
    SolveOptions o = task_->config.bb;
    o.bound_window = 1;  // the thesis: sub-task bounds alone
    thesis_ = std::make_unique<SolveResult>(task_->solve(o));
    o.bound_window = 3;
    windows_ = std::make_unique<SolveResult>(task_->solve(o));
  }
  static void TearDownTestSuite() {
    windows_.reset();
    thesis_.reset();
    task_.reset();
  }
  static inline std::unique_ptr<Experiment> task_;
  static inline std::unique_ptr<SolveResult> thesis_, windows_;
};

TEST_F(FourCrossings, WindowBoundsCullWhatSubtaskBoundsLeaveAndLoseNoOptimum) {
  const SolveResult &a = *thesis_, &b = *windows_;
  EXPECT_EQ(a.homotopy_classes, 90u);  // 2 * 3 * 5 * 3
  ASSERT_TRUE(a.certified);
  ASSERT_TRUE(b.certified);
  EXPECT_EQ(a.culled_by_window_bounds, 0);
  EXPECT_EQ(a.promising_after_window_bounds, a.promising_classes);
  // the same global optimum (same class; costs within the deformation's convergence, 1e-6 relative)
  EXPECT_EQ(b.best_route, a.best_route);
  EXPECT_NEAR(b.best_cost, a.best_cost, 1e-6 * a.best_cost);
  // the same sub-task bounds, so the same promising classes by the thesis's count; fewer deformed
  EXPECT_EQ(b.promising_classes, a.promising_classes);
  EXPECT_GT(b.culled_by_window_bounds, 0);
  EXPECT_LT(b.promising_after_window_bounds, b.promising_classes);
  EXPECT_LT(b.deformed_classes, a.deformed_classes);
  EXPECT_GT(b.window_bounds_computed, 0);
  // every local optimum costs, over each sub-task and window of its route, at least the bound
  // there (to the repair's 1e-3): the bound repair finds nothing to lower on this task (on
  // ch3_general it lowers one window, 23.72 to 5.17: scripts/reproduce)
  for (const auto* r : {&a, &b}) {
    EXPECT_EQ(r->bound_repairs, 0);
    EXPECT_EQ(r->repair_rounds, 0);
  }
}

TEST_F(FourCrossings, WindowBoundsHoldAndAreTighter) {
  // every deformed class's bound (sub-task or window) is below its optima (tolerance as in Task 2);
  // the window bound of the optimal class is closer to its cost than the sub-task bound
  for (const auto* r : {thesis_.get(), windows_.get()})
    for (const auto& o : r->local_optima) EXPECT_LE(o.lower_bound, o.cost * (1 + 1e-6)) << o.route;
  auto bound_of = [](const SolveResult& r, const std::string& route) {
    for (const auto& o : r.local_optima)
      if (o.route == route && o.lower_bound > 0.0) return o.lower_bound;
    return 0.0;
  };
  const double sub = bound_of(*thesis_, thesis_->best_route), win = bound_of(*windows_, windows_->best_route);
  EXPECT_GT(win, sub);
  EXPECT_LE(win, windows_->best_cost);
}

// A window bound lies below every path of its classes. The window of sub-tasks 2-4 in 2a[0,1] 3a
// 4a: its swept initial path turns q3 by a whole turn more than the class's optimum does and
// deforms to 7.99 in the same classes; its sweep to the seeds' ends deforms to 2.087. The bound
// is the smallest over all four initial paths (before session 17 the last two were tried only when
// the first two failed, and the bound was 7.99), so it lies below the class's complete optimum's
// cost over the window (2.094)
TEST(WindowBounds, AWindowBoundLiesBelowTheCompleteOptimumOfItsClasses) {
  const Experiment e("ch3_four_crossings");
  const auto& c = e.config;
  const auto roadmap = roadmap::build_roadmap(*c.chain, *c.task, e.model);
  GlobalProblem problem(*c.chain, *c.task, e.model, roadmap, c.bb.deform.criterion);
  std::vector<std::vector<SubtaskClassData>> classes;
  SubtaskSearchStats stats;
  for (int k = 0; k < problem.subtasks(); ++k) {
    classes.push_back(seed_subtask(problem, k, c.bb.subtask, stats));
    deform_subtask(problem, k, classes.back(), c.bb.subtask, c.bb.deform, stats);
  }
  const auto weight = [&](const RoadmapEdge& edge) {
    for (const auto& x : classes[static_cast<size_t>(roadmap.graph->graph()[edge].subtask)])
      if (x.edge == edge) return x.lower_bound();
    return 0.0;
  };
  RouteQueue queue(*roadmap.graph, weight);
  std::vector<RoadmapEdge> route;
  double lb = 0.0;
  bool found = false;
  while (!found && queue.next(route, lb)) found = problem.route_text(route) == "S 1a 2a[0,1] 3a 4a T";
  ASSERT_TRUE(found);
  RouteJoiner joiner(problem, classes);
  auto initial = joiner.join_all(route, c.bb.join_fraction);
  if (!initial) initial = joiner.sweep_chain(route);
  if (!initial) initial = joiner.seed_chain(route, 0, false);
  ASSERT_TRUE(initial);
  const auto complete = complete_deform_options(c.bb.deform, roadmap, c.bb.complete_nodes_per_subtask);
  const auto optimum = deform::deform_path(*c.chain, *c.task, *initial, complete);
  ASSERT_TRUE(optimum.converged && optimum.stayed_in_class);
  ASSERT_TRUE(problem.route_of(optimum.path) == route);
  const double over_window = rikc_path_cost(*c.chain, c.bb.deform.criterion, optimum.path, problem.subtask(1).t0, problem.subtask(3).t1);
  WindowBounds windows(problem, joiner, 3, complete, weight, c.bb.join_fraction, c.bb.optimum_tolerance);
  (void)windows.route_bound(route, std::numeric_limits<double>::infinity());
  const auto bound = windows.computed_bound(route, 1, 3);
  ASSERT_TRUE(bound);
  // (the repair's tolerance: the mesh's cost against the spline's)
  EXPECT_LE(*bound, over_window * (1 + 1e-3)) << "window " << *bound << ", the optimum over it " << over_window;
  EXPECT_GE(*bound, weight(route[1]) + weight(route[2]) + weight(route[3]));  // the singles
  {  // the initial paths deformed on two threads give the same bounds, to the bit
    RouteJoiner joiner2(problem, classes);
    WindowBounds two(problem, joiner2, 3, complete, weight, c.bb.join_fraction, c.bb.optimum_tolerance, nullptr, 2);
    EXPECT_EQ(two.route_bound(route, std::numeric_limits<double>::infinity()),
              windows.route_bound(route, std::numeric_limits<double>::infinity()));
    EXPECT_EQ(two.computed_bound(route, 1, 3), bound);
    EXPECT_EQ(two.computed(), windows.computed());
    EXPECT_EQ(two.lowered_by_least_travel(), windows.lowered_by_least_travel());
  }
  {  // a look-ahead's windows (Step 5 at two threads) count, and the repair sees them, only once a
     // committed call uses them; that call deforms nothing again
    RouteJoiner joiner3(problem, classes);
    WindowBounds ahead(problem, joiner3, 3, complete, weight, c.bb.join_fraction, c.bb.optimum_tolerance);
    int deformed = 0;
    ahead.on_window = [&](int, int, int) { ++deformed; };
    const double looked = ahead.route_bound(route, std::numeric_limits<double>::infinity(), /*commit=*/false);
    EXPECT_GT(deformed, 0);
    EXPECT_EQ(ahead.computed(), 0);
    EXPECT_FALSE(ahead.computed_bound(route, 1, 3));
    EXPECT_FALSE(ahead.computed_optimum(route, 1, 3));
    EXPECT_FALSE(ahead.repair(route, 1, 3, 0.0, nullptr, nullptr));
    deformed = 0;
    EXPECT_EQ(ahead.route_bound(route, std::numeric_limits<double>::infinity()), looked);
    EXPECT_EQ(deformed, 0);
    EXPECT_EQ(ahead.computed(), windows.computed());
    EXPECT_EQ(ahead.failed(), windows.failed());
    EXPECT_EQ(ahead.computed_bound(route, 1, 3), bound);
    // windows never committed are dropped at the end of a round (forget_uncommitted), committed ones kept
    RouteJoiner joiner5(problem, classes);
    WindowBounds dropped(problem, joiner5, 3, complete, weight, c.bb.join_fraction, c.bb.optimum_tolerance);
    dropped.on_window = [&](int, int, int) { ++deformed; };
    (void)dropped.route_bound(route, std::numeric_limits<double>::infinity(), /*commit=*/false);
    dropped.forget_uncommitted();
    deformed = 0;
    EXPECT_EQ(dropped.route_bound(route, std::numeric_limits<double>::infinity()), looked);
    EXPECT_GT(deformed, 0);  // computed again
    dropped.forget_uncommitted();
    deformed = 0;
    EXPECT_EQ(dropped.route_bound(route, std::numeric_limits<double>::infinity()), looked);
    EXPECT_EQ(deformed, 0);  // committed: kept
    EXPECT_EQ(dropped.computed(), windows.computed());
  }
  {  // a route whose committed windows alone take one of its partitions to the cutoff is culled
     // without a deformation (session 24): another route through some of the same windows
    const auto& g = roadmap.graph->graph();
    std::optional<std::vector<RoadmapEdge>> other;  // another class between the same nodes in one sub-task
    int changed = -1;
    for (size_t k = 0; k < route.size() && !other; ++k)
      for (const auto parallel : boost::make_iterator_range(boost::edges(g)))
        if (parallel != route[k] && boost::source(parallel, g) == boost::source(route[k], g) &&
            boost::target(parallel, g) == boost::target(route[k], g)) {
          other = route, (*other)[k] = parallel, changed = static_cast<int>(k);
          break;
        }
    ASSERT_TRUE(other) << "no second class between the nodes of any of the route's sub-tasks";
    RouteJoiner joiner4(problem, classes);
    WindowBounds known(problem, joiner4, 3, complete, weight, c.bb.join_fraction, c.bb.optimum_tolerance);
    (void)known.route_bound(route, std::numeric_limits<double>::infinity());
    const long computed = known.computed();
    // the windows of the route's three partitions (5 sub-tasks, windows of 3) that miss the changed one
    double singles_other = 0.0;
    for (const auto& edge : *other) singles_other += weight(edge);
    double cutoff = singles_other;
    for (const auto& [k0, len] : std::vector<std::pair<int, int>>{{0, 3}, {3, 2}, {1, 3}, {0, 2}, {2, 3}})
      if ((changed < k0 || changed >= k0 + len) && known.computed_optimum(route, k0, len)) {
        double singles = 0.0;
        for (int k = k0; k < k0 + len; ++k) singles += weight(route[static_cast<size_t>(k)]);
        cutoff = std::max(cutoff, singles_other + (*known.computed_bound(route, k0, len) - singles));
      }
    ASSERT_GT(cutoff, singles_other) << "no shared window above its singles: the test tests nothing";
    // (the partition's sum adds its windows in its own order: a rounding below this cutoff)
    cutoff -= 1e-12 * std::abs(cutoff);
    int deformed = 0;
    known.on_window = [&](int, int, int) { ++deformed; };
    EXPECT_GE(known.route_bound(*other, cutoff), cutoff);
    EXPECT_EQ(deformed, 0);
    EXPECT_EQ(known.computed(), computed);
    // above what the shared windows give, the route's own windows are deformed
    EXPECT_GE(known.route_bound(*other, std::numeric_limits<double>::infinity()), cutoff);
    EXPECT_GT(deformed, 0);
    EXPECT_GT(known.computed(), computed);
  }
  // the least-travel chain alone (session 18) lies in the window's classes, continuous, and deforms
  // to the classes' minimum, where the swept chain keeps its turn (7.99)
  const auto least = joiner.least_travel_range({route[1], route[2], route[3]}, 1);
  ASSERT_TRUE(least);
  for (int k = 1; k <= 3; ++k) EXPECT_EQ(problem.edge_of(k, problem.classify(k, *least)), route[static_cast<size_t>(k)]);
  for (size_t i = 1; i < least->size(); ++i) EXPECT_LT(((*least)[i].q - (*least)[i - 1].q).norm(), 0.5) << "a jump at t = " << (*least)[i].t;
  {
    const double t0 = problem.subtask(1).t0, t1 = problem.subtask(3).t1;
    const deform::DeformOptions d = windows.window_deform_options(1, 3);
    ASSERT_EQ(d.boundary, deform::PathBoundary::kFree);
    ASSERT_TRUE(d.required_times.empty());
    const auto r = deform::deform_path(*c.chain, c.task->window(t0, t1), to_window(*least, t0, t1), d);
    ASSERT_TRUE(r.converged && r.stayed_in_class);
    const Samples deformed = from_window(r.path, t0, t1);
    for (int k = 1; k <= 3; ++k) EXPECT_EQ(problem.edge_of(k, problem.classify(k, deformed)), route[static_cast<size_t>(k)]);
    EXPECT_LE(r.cost / (t1 - t0), over_window * (1 + 1e-3));
    const auto swept = joiner.sweep_range({route[1], route[2], route[3]}, 1);
    ASSERT_TRUE(swept);
    const auto rs = deform::deform_path(*c.chain, c.task->window(t0, t1), to_window(*swept, t0, t1), d);
    ASSERT_TRUE(rs.converged);
    EXPECT_GT(rs.cost / (t1 - t0), 2 * over_window) << "the swept chain no longer carries the turn: the comparison is moot";
  }
  // a repair lowers a window's optimum only below what it is: the optimum's cost over the window
  // lies above it (nothing to lower, the deformation from its piece reaches the same 2.087); a
  // (hypothetical) witness at half of it lowers it to half
  bool deepened = true;
  const double before = *windows.computed_optimum(route, 1, 3);
  EXPECT_FALSE(windows.repair(route, 1, 3, over_window, &optimum.path, &deepened));
  EXPECT_FALSE(deepened);
  EXPECT_EQ(*windows.computed_optimum(route, 1, 3), before);
  EXPECT_TRUE(windows.repair(route, 1, 3, 0.5 * before, nullptr, &deepened));
  EXPECT_EQ(*windows.computed_optimum(route, 1, 3), 0.5 * before);
  const double singles = weight(route[1]) + weight(route[2]) + weight(route[3]);  // (the bound never falls below them)
  EXPECT_NEAR(*windows.computed_bound(route, 1, 3), std::max(singles, (1 - c.bb.optimum_tolerance) * 0.5 * before), 1e-12);
}

// The same task with fixed ends (experiments/ch3_four_crossings_fixed.yaml, 567 classes), as
// scripts/measure_performance solves it: certified at its optimum (docs/performance.md: 2.54159,
// gap -1.04). Its window bounds decide it: window deformations kept on the complete deformation's
// nodes without refinement (tried in session 20) bound less, leave 10 of 16 promising classes, 26
// complete deformations leave their classes, and the gap is 1.11 (59 s).
TEST_F(FourCrossings, WithFixedEndsTheSolveIsCertifiedAtItsOptimum) {
  const Experiment fixed("ch3_four_crossings_fixed");
  SolveOptions o = fixed.config.bb;
  o.threads = 2;
  const SolveResult r = fixed.solve(o);
  EXPECT_TRUE(r.certified) << "gap " << r.gap << ", " << r.left_class << " complete deformations left their classes";
  EXPECT_NEAR(r.best_cost, 2.541592618, 1e-6 * 2.54);  // 1e-6 relative: the deformations' tolerance
  EXPECT_LT(r.gap, -0.5);  // the lower bound of the classes left is far above the optimum (-1.04)
  EXPECT_EQ(r.left_class, 0);
}

TEST_F(FourCrossings, NoMultistartOptimumBeatsTheCertifiedOne) {
  // a class culled by a window bound that held a cheaper optimum would show here
  MultistartOptions ms;
  ms.seeds = 8;
  const auto m = multistart(task_->problem, task_->config.bb, ms);
  ASSERT_GT(m.deformed, 0);
  for (const auto& o : m.distinct_optima) EXPECT_GE(o.cost, windows_->best_cost * (1 - 1e-6)) << o.route;
}

// Fixed ends (3.2) on Task 1 (experiments/ch3_task1_fixed.yaml): 9 classes where free ends have 2;
// the solve certifies an optimum whose path runs from the fixed start to the fixed end, and freeing
// the ends (the same task with free ends, a relaxation) can only lower the cost.
class TaskOneFixed : public SolvedOnce<TaskOneFixed> {
 public:
  static constexpr const char* kExperiment = "ch3_task1_fixed";
  static SolveOptions options(const Experiment& e) { return e.config.bb; }
};

TEST_F(TaskOneFixed, TheCertifiedOptimumJoinsTheFixedConfigurations) {
  const SolveResult& r = *result_;
  EXPECT_EQ(r.homotopy_classes, 9u);
  EXPECT_EQ(r.homotopy_classes_traversal, 9u);
  EXPECT_TRUE(r.certified) << to_string(r.stop) << ", gap " << r.gap;
  ASSERT_FALSE(r.local_optima.empty());
  // the deformation holds a fixed end exactly where the initial path has it, and every initial
  // path starts and ends at the fixed configurations: equal to rounding
  for (const auto& o : r.local_optima) {
    EXPECT_EQ(o.route.substr(0, 3), "q0 ") << o.route;
    EXPECT_EQ(o.route.substr(o.route.size() - 3), " qf") << o.route;
    EXPECT_LT((o.path.front().q - *task_->problem.ends().start).norm(), 1e-9) << o.route;
    EXPECT_LT((o.path.back().q - *task_->problem.ends().end).norm(), 1e-9) << o.route;
    EXPECT_LE(o.lower_bound, o.cost * (1 + 1e-6)) << o.route;
  }
}

// Without retries the class q0 1a[-1,-1] qf (a whole turn next to the fixed start) was left by its
// one deformation, and the strict certificate failed (session 7). Its sub-task deformations end on
// the boundary of their class (a node on the pinch of the bifurcation branch): those local minima of
// the class's closure bound it now, so it is culled before its turn, and without retries the solve
// is certified strictly, with the same optimum.
TEST_F(TaskOneFixed, ClosureBoundsCertifyWithoutRetries) {
  SolveOptions o = *options_;
  o.retry_initial_paths = 0;
  const SolveResult r = task_->solve(o);
  EXPECT_NEAR(r.best_cost, result_->best_cost, 1e-9 * result_->best_cost);
  EXPECT_GT(r.subtask_stats.at_boundary, 0);
  EXPECT_TRUE(r.unsearched.empty()) << r.unsearched.front().route << ": " << r.unsearched.front().reason;
  EXPECT_TRUE(r.certified) << "gap " << r.gap;
  EXPECT_TRUE(result_->unsearched.empty());
  EXPECT_TRUE(result_->certified_without_left);  // implied by the strict one
}

// The closure bounds hold: with every class deformed (no culling) each local optimum costs at least
// its class's lower bound, the closure bounds included (q0 1a[-1,-1] qf among them: deformed in its
// class by the retries, cost 50.3); tolerance: the solver's optimum_tolerance 1e-3, the
// discretisation margin every bound carries.
TEST_F(TaskOneFixed, EveryOptimumCostsAtLeastItsClosureBound) {
  SolveOptions o = *options_;
  o.cull = false;
  const SolveResult r = task_->solve(o);
  EXPECT_GT(r.subtask_stats.at_boundary, 0);
  ASSERT_GE(r.local_optima.size(), 2u);
  bool wrapped = false;
  for (const auto& opt : r.local_optima) {
    EXPECT_GE(opt.cost, (1 - 1e-3) * opt.lower_bound) << opt.route;
    wrapped = wrapped || opt.route == "q0 1a[-1,-1] qf";
  }
  EXPECT_TRUE(wrapped) << "the class that winds a whole turn next to q0 was not deformed in its class";
}

// Each problem relaxes the next: free ends, one end fixed, both fixed. The classes: 2, then 5 from
// the fixed start (R^{C1} from its arc), 3 to the fixed end (R^{C2} to its manifold), then 9.
TEST_F(TaskOneFixed, FreeEndsCostNoMoreThanOneFixedEndAndThatNoMoreThanTwo) {
  double cost[3];
  const std::pair<deform::PathBoundary, std::uint64_t> cases[3] = {
      {deform::PathBoundary::kFree, 2u}, {deform::PathBoundary::kFixedStart, 5u}, {deform::PathBoundary::kFixedEnd, 3u}};
  for (int i = 0; i < 3; ++i) {
    const auto& fixed = task_->problem.ends();
    rikc::EndConditions ends{cases[i].first, std::nullopt, std::nullopt};
    if (rikc::holds_end(ends.boundary, 0)) ends.start = fixed.start;
    if (rikc::holds_end(ends.boundary, 1)) ends.end = fixed.end;
    const SolveResult r = task_->solve(*options_, ends);
    EXPECT_EQ(r.homotopy_classes, cases[i].second) << deform::to_string(cases[i].first);
    EXPECT_TRUE(r.certified) << deform::to_string(cases[i].first);
    cost[i] = r.best_cost;
    RecordProperty(std::string(deform::to_string(cases[i].first)) + "_cost", std::to_string(r.best_cost));
  }
  // tolerance: the solver's optimum_tolerance (1e-3), since the optima lie in different classes
  // deformed on different nodes
  for (const int one : {1, 2}) {
    EXPECT_LE(cost[0], cost[one] * (1 + 1e-3));
    EXPECT_LE(cost[one], result_->best_cost * (1 + 1e-3));
  }
}

// Periodic ends (3.3) on a circle that crosses d3 twice (experiments/ch3_periodic_circle.yaml):
// 18 closed classes; the certified optimum is a cycle in the task's own time, and deforming it
// there again with periodic ends (other node times, no shift) finds the same cost.
class PeriodicCircle : public SolvedOnce<PeriodicCircle> {
 public:
  static constexpr const char* kExperiment = "ch3_periodic_circle";
  static SolveOptions options(const Experiment& e) { return e.config.bb; }
};

TEST_F(PeriodicCircle, TheCertifiedOptimumIsACycle) {
  const SolveResult& r = *result_;
  EXPECT_EQ(r.homotopy_classes, 18u);
  EXPECT_EQ(r.homotopy_classes_traversal, 18u);
  EXPECT_TRUE(r.certified) << to_string(r.stop) << ", gap " << r.gap;
  EXPECT_GT(r.time_shift, 0.0);
  ASSERT_GE(r.local_optima.size(), 2u);
  for (const auto& o : r.local_optima) {
    EXPECT_EQ(o.route.substr(0, 2), o.route.substr(o.route.size() - 2)) << o.route;  // a closed route
    ASSERT_NEAR(o.path.front().t, 0.0, 1e-12);
    ASSERT_NEAR(o.path.back().t, 1.0, 1e-12);
    const JointVector d = o.path.back().q - o.path.front().q;
    for (int i = 0; i < d.size(); ++i)  // whole turns, to rounding
      EXPECT_NEAR(d[i], 2 * std::numbers::pi * std::round(d[i] / (2 * std::numbers::pi)), 1e-9) << o.route;
    EXPECT_LE(o.lower_bound, o.cost * (1 + 1e-6)) << o.route;
  }
  // the circle is symmetric about the x axis, so the optimum has a mirror image in another class
  // (costs within the discretisation's 1e-4, the solver's optimum_tolerance is 1e-3)
  EXPECT_NE(r.local_optima[0].route, r.local_optima[1].route);
  EXPECT_NEAR(r.local_optima[1].cost, r.local_optima[0].cost, 1e-4 * r.local_optima[0].cost);
}

TEST_F(PeriodicCircle, TheOptimumIsLocallyOptimalInTheTasksOwnTime) {
  deform::DeformOptions d = task_->config.deform;
  ASSERT_EQ(d.boundary, deform::PathBoundary::kPeriodic);
  const auto again = deform::deform_path(*task_->config.chain, *task_->config.task, result_->best_path, d);
  ASSERT_TRUE(again.converged) << again.message;
  EXPECT_TRUE(again.stayed_in_class);
  EXPECT_LE(again.task_error, d.task_error_threshold);
  // other nodes, the same optimum: within the solver's optimum_tolerance (1e-3), which covers the
  // ~1e-4 discretisation differences between node placements
  EXPECT_NEAR(again.cost, result_->best_cost, 1e-3 * result_->best_cost);
  RecordProperty("shifted_cost", std::to_string(result_->best_cost));
  RecordProperty("unshifted_cost", std::to_string(again.cost));
}

// Step 2 on every sub-task: the classes and their seeds, without deformations
std::vector<std::vector<SubtaskClassData>> seeded_classes(GlobalProblem& problem, const SubtaskSearchOptions& options) {
  std::vector<std::vector<SubtaskClassData>> classes;
  SubtaskSearchStats stats;
  for (int k = 0; k < problem.subtasks(); ++k) classes.push_back(seed_subtask(problem, k, options, stats));
  return classes;
}

// Every route of the roadmap, in the queue's order (all weights 0)
template <class F>
int for_every_route(const roadmap::Roadmap& roadmap, F&& f) {
  RouteQueue queue(*roadmap.graph, [](const RoadmapEdge&) { return 0.0; });
  std::vector<RoadmapEdge> route;
  double lb = 0.0;
  int routes = 0;
  while (queue.next(route, lb)) ++routes, f(route);
  return routes;
}

// Step 4's last resort (RouteJoiner::seed_chain): the Step 2 seeds of a route's classes, chained where
// one's end sample is the next one's start. On the four-crossing task (90 routes, Step 2 only): every
// chain it returns runs from t = 0 to 1 in increasing time, meets itself at every coregular time
// (the configurations either side of the join within the 1e-9 at which seed_chain calls two samples
// one), with no step larger than the seeds' own, in exactly its route; and it chains most routes:
// 78 of 90 measured (70 asked, so that a change of Step 2's sampling fails here only if it costs
// more than one route in ten).
TEST(SeedChain, EveryChainRunsInItsRoute) {
  const Experiment e("ch3_four_crossings");
  const auto roadmap = roadmap::build_roadmap(*e.config.chain, *e.config.task, e.model);
  GlobalProblem problem(*e.config.chain, *e.config.task, e.model, roadmap, e.config.bb.deform.criterion);
  const auto classes = seeded_classes(problem, e.config.bb.subtask);
  double largest_seed_step = 0.0;
  for (const auto& sub : classes)
    for (const auto& c : sub)
      for (const auto& seed : c.seeds)
        for (size_t i = 1; i < seed.size(); ++i) largest_seed_step = std::max(largest_seed_step, (seed[i].q - seed[i - 1].q).norm());
  RouteJoiner joiner(problem, classes);
  std::vector<double> coregular;
  for (int k = 1; k < problem.subtasks(); ++k) coregular.push_back(problem.subtask(k).t0);
  int chained = 0;
  const int routes = for_every_route(roadmap, [&](const std::vector<RoadmapEdge>& route) {
    const auto path = joiner.seed_chain(route, 0, false);
    if (!path) return;
    ++chained;
    ASSERT_GE(path->size(), 2u);
    EXPECT_NEAR(path->front().t, 0.0, 1e-12);
    EXPECT_NEAR(path->back().t, 1.0, 1e-12);
    for (size_t i = 1; i < path->size(); ++i) {
      ASSERT_GT((*path)[i].t, (*path)[i - 1].t) << problem.route_text(route) << " at sample " << i;
      ASSERT_LE(((*path)[i].q - (*path)[i - 1].q).norm(), largest_seed_step + 1e-9) << problem.route_text(route) << " at sample " << i;
    }
    for (const double tc : coregular) {  // one sample at each join, and the chain continuous there
      const auto at = std::find_if(path->begin(), path->end(), [&](const auto& smp) { return std::abs(smp.t - tc) < 1e-12; });
      ASSERT_NE(at, path->end()) << problem.route_text(route) << ": no sample at the coregular time " << tc;
      EXPECT_EQ(std::count_if(path->begin(), path->end(), [&](const auto& smp) { return std::abs(smp.t - tc) < 1e-12; }), 1);
    }
    const auto r = problem.route_of(*path);
    ASSERT_TRUE(r.has_value()) << problem.route_text(route);
    EXPECT_EQ(problem.route_text(*r), problem.route_text(route));
  });
  EXPECT_EQ(routes, 90);
  RecordProperty("chained", std::to_string(chained));
  EXPECT_GE(chained, 70) << chained << " of " << routes << " routes chained";
}

// The least-travel chain (session 18) over every route of the four-crossing task, with free and
// with fixed ends (the roadmap of ch3_four_crossings_fixed: a fixed end is the one candidate of its
// junction, and has no free piece): wherever it returns a path, the path spans the range in
// increasing time, realises the task, runs in the route's classes, keeps a fixed end exactly, and
// is continuous at every junction; and it returns one for most routes and for most windows of two
// sub-tasks at either end (Step 2's classes are not needed: it takes them from the roadmap). The
// first 30 routes of each (about 10 s)
TEST(LeastTravelChain, EveryChainRunsInItsRoute) {
  for (const char* name : {"ch3_four_crossings", "ch3_four_crossings_fixed"}) {
    SCOPED_TRACE(name);
    const Experiment e(name);
    const BoundaryTask bt = boundary_task(e.problem, e.model, for_problem(e.config.bb, e.problem));
    const auto roadmap = roadmap::build_roadmap(*e.config.chain, bt.task, e.model, bt.roadmap);
    GlobalProblem problem(*e.config.chain, bt.task, e.model, roadmap, e.config.bb.deform.criterion);
    const std::vector<std::vector<SubtaskClassData>> classes(static_cast<size_t>(problem.subtasks()));
    RouteJoiner joiner(problem, classes);
    const int K = problem.subtasks();
    const bool fixed = bt.roadmap.fixed_start.has_value();
    int chained = 0, windows = 0, windows_chained = 0, routes = 0;
    constexpr int kRoutes = 30;  // the first of the roadmap's routes (90 and 567; all of them take 160 s)
    (void)for_every_route(roadmap, [&](const std::vector<RoadmapEdge>& route) {
      if (routes >= kRoutes) return;
      ++routes;
      for (const auto& [k0, len] : std::vector<std::pair<int, int>>{{0, K}, {0, 2}, {K - 2, 2}}) {
        const std::vector<RoadmapEdge> edges(route.begin() + k0, route.begin() + k0 + len);
        const auto path = joiner.least_travel_range(edges, k0);
        if (len < K) ++windows;
        if (!path) continue;
        ++(len == K ? chained : windows_chained);
        const std::string where = problem.route_text(route) + " [" + std::to_string(k0) + ", " + std::to_string(k0 + len) + ")";
        ASSERT_GE(path->size(), 2u);
        EXPECT_NEAR(path->front().t, problem.subtask(k0).t0, 1e-12) << where;
        EXPECT_NEAR(path->back().t, problem.subtask(k0 + len - 1).t1, 1e-12) << where;
        for (size_t i = 1; i < path->size(); ++i) {
          ASSERT_GT((*path)[i].t, (*path)[i - 1].t) << where << " at sample " << i;
          ASSERT_LT(((*path)[i].q - (*path)[i - 1].q).norm(), 0.5) << where << ": a jump at t = " << (*path)[i].t;
        }
        double task_error = 0.0;
        for (const auto& smp : *path) {
          TaskVector x, f;
          bt.task.evaluate(smp.t, x);
          rikc::forward_map(*e.config.chain, bt.task.space(), smp.q, f);
          task_error = std::max(task_error, (f - x).norm());
        }
        EXPECT_LT(task_error, 1e-6) << where;  // the planners' task tolerance is 1e-8, their projections' 1e-7
        for (int k = k0; k < k0 + len; ++k)
          EXPECT_EQ(problem.edge_of(k, problem.classify(k, piece_of(*path, problem.subtask(k).t0, problem.subtask(k).t1))),
                    route[static_cast<size_t>(k)]) << where << ", sub-task " << k;
        if (fixed && k0 == 0) {
          EXPECT_LT((path->front().q - *bt.roadmap.fixed_start).norm(), 1e-9) << where;
        }
        if (fixed && k0 + len == K) {
          EXPECT_LT((lift_near(path->back().q, *bt.roadmap.fixed_end, problem.angles()) - *bt.roadmap.fixed_end).norm(), 1e-9) << where;
        }
      }
    });
    EXPECT_EQ(routes, kRoutes);
    RecordProperty(std::string(name) + "_chained", std::to_string(chained) + " of " + std::to_string(routes));
    EXPECT_GE(2 * chained, routes) << chained << " of " << routes << " routes chained";
    EXPECT_GE(2 * windows_chained, windows) << windows_chained << " of " << windows << " windows chained";
  }
}

// The cyclic chain on the periodic circle (the task shifted onto its first coregular value, the
// roadmap closed, as the solve builds them): every chain returned closes, q(1) - q(0) whole turns
// to rounding, in its closed route.
TEST(SeedChain, ACyclicChainClosesInItsRoute) {
  const Experiment e("ch3_periodic_circle");
  SolveOptions o = for_problem(e.config.bb, e.problem);
  const BoundaryTask bt = boundary_task(e.problem, e.model, o);
  const auto roadmap = roadmap::build_roadmap(*e.config.chain, bt.task, e.model, bt.roadmap);
  GlobalProblem problem(*e.config.chain, bt.task, e.model, roadmap, e.config.bb.deform.criterion);
  const auto classes = seeded_classes(problem, o.subtask);
  RouteJoiner joiner(problem, classes);
  int closed = 0;
  const int routes = for_every_route(roadmap, [&](const std::vector<RoadmapEdge>& route) {
    const auto path = joiner.seed_chain(route, 0, true);
    if (!path) return;
    ++closed;
    const JointVector d = path->back().q - path->front().q;
    for (int i = 0; i < d.size(); ++i)
      EXPECT_NEAR(d[i], 2 * std::numbers::pi * std::round(d[i] / (2 * std::numbers::pi)), 1e-9) << problem.route_text(route);
    const auto r = problem.route_of(*path);
    ASSERT_TRUE(r.has_value()) << problem.route_text(route);
    EXPECT_EQ(problem.route_text(*r), problem.route_text(route));
  });
  EXPECT_EQ(routes, 18);
  RecordProperty("closed", std::to_string(closed));
  EXPECT_GE(closed, 1);
}

// A closed spline nobody tuned to (the task family ch3_crossings, K = 2, periodic, seed 5: what the
// sweep test generates). Its cheapest class by bound, 0a 1a[0,1] 0a, had no initial path (both
// closing joins meet the start at the coregular time t = 0 = 1, where they missed the branch or lost
// the crossing), so the solve stopped uncertified with gap 6.05; closed by sweeping the last
// sub-task again, every class taken gets its path and the solve is certified.
TEST(ClosedSpline, AGeneratedClosedTaskIsCertified) {
  sweep::TaskFamilySpec spec;
  spec.crossings = {2};
  spec.ends = "periodic";
  spec.seed = 5;
  const auto tasks = sweep::generate_tasks(spec);
  ASSERT_EQ(tasks.size(), 1u);
  const io::Config config = io::parse_config(YAML::Load(tasks.front().yaml), tasks.front().name);
  const rikc::Problem problem = io::make_problem(config);
  const arms::PlanarThreeRBifurcations model(*config.chain, config.task->space());
  SolveOptions o = config.bb;
  const SolveResult r = global::solve(problem, model, o);
  EXPECT_EQ(r.homotopy_classes, 18u);
  EXPECT_EQ(r.initial_path_failures, 0);
  EXPECT_TRUE(r.unsearched.empty()) << r.unsearched.front().route << ": " << r.unsearched.front().reason;
  EXPECT_TRUE(r.certified) << "gap " << r.gap;
  bool holds_optimum = false;  // the class that had no initial path holds a local optimum now
  for (const auto& o2 : r.local_optima) {
    EXPECT_EQ(o2.route.substr(0, 2), o2.route.substr(o2.route.size() - 2)) << o2.route;  // a closed route
    holds_optimum = holds_optimum || o2.route == "0a 1a[0,1] 0a";
  }
  EXPECT_TRUE(holds_optimum);
  RecordProperty("best_cost", std::to_string(r.best_cost));
}

}  // namespace
}  // namespace bb::global
