// The bb-roadmap (Sec. 3.4): sub-task roadmaps of Tables 3.1-3.2, the coregular values and W-sheets
// of the Ch. 3 arm, and the 4,556,250 classes of the 12-crossing task (Sec. 3.7.3) by (3.4) and by
// traversal of the graph.
#include <gtest/gtest.h>

#include <numbers>
#include <sstream>

#include "instant/start_projection.hpp"
#include "io/config.hpp"
#include "arms/planar_3r/planar_three_r_bifurcations.hpp"
#include "roadmap/roadmap_builder.hpp"

namespace bb::roadmap {
namespace {
using arms::PlanarThreeRBifurcations;

io::Config load(const std::string& name) {
  return io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/" + name + ".yaml");
}

TEST(SubtaskRoadmap, TablesGiveThreeAndFiveClassesPerStartNode) {
  EXPECT_EQ(make_subtask_roadmap(SubtaskKind::kCoregular, 2).classes_per_start_node(), 3);  // Table 3.1
  EXPECT_EQ(make_subtask_roadmap(SubtaskKind::kCoregular, 2).edges.size(), 6u);
  EXPECT_EQ(make_subtask_roadmap(SubtaskKind::kCoregular, 1).classes_per_start_node(), 5);  // Table 3.2
  EXPECT_EQ(make_subtask_roadmap(SubtaskKind::kCoregular, 1).edges.size(), 10u);
  EXPECT_EQ(make_subtask_roadmap(SubtaskKind::kStart, 1).edges.size(), 2u);
  EXPECT_EQ(make_subtask_roadmap(SubtaskKind::kTerminal, 2).classes_per_start_node(), 1);
  EXPECT_EQ(make_subtask_roadmap(SubtaskKind::kStart, 2).label(), "S2");
  EXPECT_THROW((void)make_subtask_roadmap(SubtaskKind::kCoregular, 3), InvalidInput);
  // every class of Table 3.2 has at most one crossing of each connection path: no self-motion cycle
  for (const auto& e : make_subtask_roadmap(SubtaskKind::kCoregular, 1).edges)
    EXPECT_LE(std::abs(e.crossings[0]) + std::abs(e.crossings[1]), 2);
}

TEST(BifurcationBranchRoadmap, FormulaAndTraversalAgreeOnHandBuiltSequences) {
  // S1, C2, C1, C2, T1: 2 * 3 * 5 * 3 = 90
  std::vector<SubtaskPlacement> s;
  for (const auto& [kind, w] : std::vector<std::pair<SubtaskKind, int>>{
           {SubtaskKind::kStart, 1}, {SubtaskKind::kCoregular, 2}, {SubtaskKind::kCoregular, 1},
           {SubtaskKind::kCoregular, 2}, {SubtaskKind::kTerminal, 1}}) {
    auto r = make_subtask_roadmap(kind, w);
    std::vector<int> a(static_cast<size_t>(r.start_nodes)), b(static_cast<size_t>(r.end_nodes));
    for (size_t i = 0; i < a.size(); ++i) a[i] = static_cast<int>(a.size() - 1 - i);  // a permuted labelling
    for (size_t i = 0; i < b.size(); ++i) b[i] = static_cast<int>(i);
    s.push_back({r, a, b});
  }
  const BifurcationBranchRoadmap g(s, {0.0, 0.2, 0.4, 0.6, 0.8, 1.0});
  EXPECT_EQ(g.count_classes_by_formula(), 90u);
  EXPECT_EQ(g.count_classes_by_traversal(), 90u);
  std::ostringstream dot;
  g.write_dot(dot);
  EXPECT_NE(dot.str().find("digraph"), std::string::npos);
  EXPECT_NE(dot.str().find("\"S\""), std::string::npos);
  // mismatched neighbours are refused
  s[1].roadmap = make_subtask_roadmap(SubtaskKind::kWhole, 1);
  s[1].start_map = s[1].end_map = {0};
  EXPECT_THROW(BifurcationBranchRoadmap(s, {0.0, 0.2, 0.4, 0.6, 0.8, 1.0}), InvalidInput);
}

TEST(PlanarThreeRBifurcations, SheetsManifoldsAndConnectionFamiliesOfTheChapterThreeArm) {
  const auto config = load("ch3_task3");
  const PlanarThreeRBifurcations model(*config.chain, config.task->space());
  EXPECT_NEAR(model.condition_radius(0), 0.2, 1e-12);
  EXPECT_NEAR(model.condition_radius(1), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(model.condition_radius(2), 7.0 / 15.0, 1e-12);
  ASSERT_EQ(model.sheets().size(), 4u);
  const int expected[] = {2, 1, 2, 1};  // Sec. 3.7.1
  for (int s = 0; s < 4; ++s) EXPECT_EQ(model.manifold_count(s), expected[s]) << "W-sheet " << s + 1;
  EXPECT_EQ(model.connection_paths(1), 0);  // W-sheet 2: no family spans it
  ASSERT_TRUE(model.family(2).has_value());  // W-sheet 3: q3 = pi (Task 2, Fig. 3.12)
  EXPECT_EQ(model.family(2)->pair, 23);
  EXPECT_EQ(model.family(2)->sigma, -1);
  ASSERT_TRUE(model.family(3).has_value());  // W-sheet 4: link 1 along p (Task 3, Fig. 3.13)
  EXPECT_EQ(model.family(3)->pair, 12);
  // connection configurations realise the task point, have two dependent twists, and zero g
  for (const int s : {2, 3}) {
    const double r = 0.5 * (model.sheets()[static_cast<size_t>(s)][0] + model.sheets()[static_cast<size_t>(s)][1]);
    TaskVector x(2);
    x << r * std::cos(0.7), r * std::sin(0.7);
    for (const int path : {0, 1}) {
      const JointVector q = model.connection_configuration(s, path, x);
      const double l1 = 0.4, l2 = 1.0 / 3.0, l3 = 4.0 / 15.0;
      const Vector2 p(l1 * std::cos(q[0]) + l2 * std::cos(q[0] + q[1]) + l3 * std::cos(q[0] + q[1] + q[2]),
                      l1 * std::sin(q[0]) + l2 * std::sin(q[0] + q[1]) + l3 * std::sin(q[0] + q[1] + q[2]));
      EXPECT_LT((p - x.head<2>()).norm(), 1e-12);
      EXPECT_NEAR(model.connection_function(s, x, q), 0.0, 1e-12);
      EXPECT_EQ(model.connection_path_of(s, x, q), path);
    }
  }
}

TEST(PlanarThreeRBifurcations, CoregularValuesByRootFinding) {
  const auto config = load("ch3_general");
  const PlanarThreeRBifurcations model(*config.chain, config.task->space());
  const auto cv = model.coregular_values(*config.task);
  ASSERT_EQ(cv.size(), 12u);
  for (const auto& c : cv) {
    TaskVector x;
    config.task->evaluate(c.t, x);
    EXPECT_EQ(c.condition, 2);
    EXPECT_NEAR(x.head<2>().norm(), 7.0 / 15.0, 1e-12);  // toms748 to 50 bits in t
  }
}

std::vector<int> identity(int n) {
  std::vector<int> m(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) m[static_cast<size_t>(i)] = i;
  return m;
}

SubtaskPlacement placed(SubtaskRoadmap r) {
  const int a = r.start_nodes, b = r.end_nodes;
  return {std::move(r), identity(a), identity(b)};
}

// Counts checked by hand: the transfer matrices are C2 = 3 I and C1 = [[3, 2], [2, 3]] (Tables
// 3.1-3.2); a fixed start on arc 0 has the C1 row (3, 2), a fixed end on arc 1 the C1 column (2, 3).
TEST(BifurcationBranchRoadmap, FixedEndsAndClosedRoutesAgreeByMatricesAndTraversal) {
  EXPECT_EQ(make_fixed_end_roadmap(SubtaskKind::kStart, 1, 0, -1).edges.size(), 5u);
  EXPECT_EQ(make_fixed_end_roadmap(SubtaskKind::kStart, 2, 1, -1).edges.size(), 3u);
  EXPECT_EQ(make_fixed_end_roadmap(SubtaskKind::kWhole, 1, 0, 0).edges.size(), 3u);  // direct and one turn either way
  EXPECT_EQ(make_fixed_end_roadmap(SubtaskKind::kTerminal, 1, -1, 1).label(), "T1(qf)");
  EXPECT_THROW((void)make_fixed_end_roadmap(SubtaskKind::kWhole, 2, 0, 1), InvalidInput);  // two manifolds: no path
  EXPECT_THROW((void)make_fixed_end_roadmap(SubtaskKind::kStart, 1, -1, -1), InvalidInput);
  // q0 -> C2 -> C1 -> C2 -> qf: (3, 2) 3I [[3,2],[2,3]] 3I (2, 3)^T = (117, 108) . (2, 3) = 558
  std::vector<SubtaskPlacement> fixed{placed(make_fixed_end_roadmap(SubtaskKind::kStart, 1, 0, -1)),
                                      placed(make_subtask_roadmap(SubtaskKind::kCoregular, 2)),
                                      placed(make_subtask_roadmap(SubtaskKind::kCoregular, 1)),
                                      placed(make_subtask_roadmap(SubtaskKind::kCoregular, 2)),
                                      placed(make_fixed_end_roadmap(SubtaskKind::kTerminal, 1, -1, 1))};
  const BifurcationBranchRoadmap f(fixed, {0.0, 0.2, 0.4, 0.6, 0.8, 1.0});
  EXPECT_EQ(f.count_classes_by_formula(), 558u);
  EXPECT_EQ(f.count_classes_by_traversal(), 558u);
  EXPECT_EQ(f.graph()[f.vertex(0, 0)].name, "q0");
  EXPECT_EQ(f.graph()[f.vertex(5, 0)].name, "qf");
  // closed C2 C1 C2 C1: trace(([[9, 6], [6, 9]])^2) = 2 (81 + 36) = 234; closed the other way round
  // (each branch to the other one's end) the off-diagonal sum 2 * 108 = 216
  std::vector<SubtaskPlacement> cycle;
  for (const int w : {2, 1, 2, 1}) cycle.push_back(placed(make_subtask_roadmap(SubtaskKind::kCoregular, w)));
  for (const auto& [closure, classes] : std::vector<std::pair<std::vector<int>, std::uint64_t>>{{{0, 1}, 234u}, {{1, 0}, 216u}}) {
    BifurcationBranchRoadmap c(cycle, {0.0, 0.25, 0.5, 0.75, 1.0});
    EXPECT_EQ(c.count_classes_by_formula(), 450u);  // open: E(C2) N_h(C1) N_h(C2) N_h(C1) = 6 * 5 * 3 * 5 by (3.4)
    EXPECT_EQ(c.count_classes_by_traversal(), 450u);
    c.close(closure);
    EXPECT_TRUE(c.closed());
    EXPECT_EQ(c.count_classes_by_formula(), classes);
    EXPECT_EQ(c.count_classes_by_traversal(), classes);
    EXPECT_EQ(c.graph()[c.vertex(4, closure[0])].name, c.graph()[c.vertex(0, 0)].name);  // the same branch again
  }
  EXPECT_THROW(BifurcationBranchRoadmap(cycle, {0.0, 0.25, 0.5, 0.75, 1.0}).close({0, 0}), InvalidInput);
}

// Task 1 with fixed ends (experiments/ch3_task1_fixed.yaml): the fixed start's 5 classes to the two
// branches (R^{C1} from its arc), 3 from its branch to the fixed end (R^{C2}): 9 classes.
TEST(Roadmap, FixedEndsOfTaskOneGiveNineClasses) {
  const auto config = load("ch3_task1_fixed");
  const PlanarThreeRBifurcations model(*config.chain, config.task->space());
  RoadmapOptions o;
  o.fixed_start = instant::project_onto_task(*config.chain, *config.task, 0.0, *config.start, config.projection).q;
  o.fixed_end = instant::project_onto_task(*config.chain, *config.task, 1.0, *config.end, config.end_projection).q;
  const Roadmap r = build_roadmap(*config.chain, *config.task, model, o);
  ASSERT_EQ(r.subtasks.size(), 2u);
  EXPECT_EQ(r.graph->subtasks()[0].roadmap.label() + " " + r.graph->subtasks()[1].roadmap.label(), "S1(q0) T2(qf)");
  EXPECT_EQ(r.graph->count_classes_by_formula(), 9u);
  EXPECT_EQ(r.graph->count_classes_by_traversal(), 9u);
  EXPECT_EQ(r.graph->nodes_in_layer(0), 1);
  EXPECT_EQ(r.graph->nodes_in_layer(2), 1);
  // a fixed end in a W-sheet without connection paths (Task 2 starts in W-sheet 2) is refused
  const auto task2 = load("ch3_task2");
  RoadmapOptions o2;
  o2.fixed_start = instant::project_onto_task(*task2.chain, *task2.task, 0.0, *task2.start, task2.projection).q;
  EXPECT_THROW((void)build_roadmap(*task2.chain, *task2.task, model, o2), InvalidInput);
}

// Periodic ends (experiments/ch3_periodic_circle.yaml): the circle crosses d3 twice; shifted onto
// the first crossing, the sub-tasks are C2 and C1, and the closed routes number
// tr(3I [[3, 2], [2, 3]]) = 18.
TEST(Roadmap, ThePeriodicCircleHasEighteenClosedClasses) {
  const auto config = load("ch3_periodic_circle");
  const PlanarThreeRBifurcations model(*config.chain, config.task->space());
  const auto cv = model.coregular_values(*config.task);
  ASSERT_EQ(cv.size(), 2u);
  RoadmapOptions o;
  o.closed_on_condition = cv.front().condition;
  const Roadmap r = build_roadmap(*config.chain, config.task->shifted(cv.front().t), model, o);
  ASSERT_EQ(r.subtasks.size(), 2u);
  EXPECT_EQ(r.graph->subtasks()[0].roadmap.label() + " " + r.graph->subtasks()[1].roadmap.label(), "C2 C1");
  EXPECT_TRUE(r.graph->closed());
  EXPECT_NEAR(r.subtasks[0].t1, cv[1].t - cv[0].t, 1e-9);
  EXPECT_EQ(r.graph->count_classes_by_formula(), 18u);
  EXPECT_EQ(r.graph->count_classes_by_traversal(), 18u);
}

TEST(Roadmap, TheTwelveCrossingTaskHas4556250Classes) {
  const auto config = load("ch3_general");
  const PlanarThreeRBifurcations model(*config.chain, config.task->space());
  const Roadmap r = build_roadmap(*config.chain, *config.task, model);
  ASSERT_EQ(r.subtasks.size(), 13u);
  std::string pattern;
  for (int k = 0; k < r.graph->subtask_count(); ++k) pattern += r.graph->subtasks()[static_cast<size_t>(k)].roadmap.label() + " ";
  EXPECT_EQ(pattern, "S1 C2 C1 C2 C1 C2 C1 C2 C1 C2 C1 C2 T1 ");
  EXPECT_EQ(r.graph->count_classes_by_formula(), 4556250u);  // Sec. 3.7.3
  EXPECT_EQ(r.graph->count_classes_by_traversal(), 4556250u);
  // every coregular node has its two branches, every end its one manifold
  EXPECT_EQ(r.node_paths.front().size(), 1u);
  EXPECT_EQ(r.node_paths.back().size(), 1u);
  for (size_t layer = 1; layer + 1 < r.node_paths.size(); ++layer) EXPECT_EQ(r.node_paths[layer].size(), 2u);
}

}  // namespace
}  // namespace bb::roadmap
