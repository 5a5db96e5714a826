// Every long operation takes a termination condition and, stopped early, returns a valid result
// labelled as partial: the tracer, the deformation, the roadmap, the bb-algorithm and both
// baselines. The stops are deterministic (TerminationCondition::after_polls); the wall-clock
// budgets are tests/global/test_budgets.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "arms/arm_factory.hpp"
#include "deform/path_deformer.hpp"
#include "global/dynamic_programming.hpp"
#include "global/multistart.hpp"
#include "global/solver.hpp"
#include "instant/instantaneous_planner.hpp"
#include "instant/start_projection.hpp"
#include "io/config.hpp"
#include "rikc/forward_map.hpp"
#include "roadmap/roadmap_builder.hpp"

namespace bb::global {
namespace {

io::Config load(const std::string& name) {
  return io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/" + name + ".yaml");
}

// Task 1's instantaneous path from its start, the initial path of the deformation tests
std::vector<instant::PathSample> task1_path(const io::Config& c) {
  const auto q0 = instant::project_onto_task(*c.chain, *c.task, 0.0, *c.start, c.projection).q;
  auto r = instant::InstantaneousPlanner(*c.chain, *c.task, c.planner).plan(q0);
  EXPECT_TRUE(r.completed());
  return r.samples;
}

TEST(Termination, ATraceStoppedMidwayIsAPartialPathOnTheTaskLabelledTerminated) {
  const auto c = load("ch3_task1");
  selfmotion::SelfMotionTracer tracer(*c.chain, c.task->space());
  TaskVector x;
  c.task->evaluate(0.0, x);
  const auto q0 = instant::project_onto_task(*c.chain, *c.task, 0.0, *c.start, c.projection).q;
  const auto whole = tracer.try_trace(x, q0);
  ASSERT_TRUE(whole.path);
  EXPECT_TRUE(whole.path->closed());  // W-sheet 4: one closed manifold
  const auto part = tracer.try_trace(x, q0, nullptr, TerminationCondition::after_polls(6));
  ASSERT_EQ(part.status, selfmotion::TraceStatus::kTraced) << part.message;
  ASSERT_TRUE(part.path);
  EXPECT_FALSE(part.path->closed());
  EXPECT_EQ(part.path->upper_stop().reason, selfmotion::StopReason::kTerminated);
  EXPECT_GT(part.path->length(), 0.0);
  EXPECT_LT(part.path->length(), whole.path->length());
  // the partial path realises the task point: its samples to the Newton tolerance (the ends are
  // samples), the cubic Hermite between them to its interpolation error (O(h^4), h <= max_step 0.05)
  TaskVector f;
  for (const double psi : {part.path->lower_bound(), part.path->upper_bound()}) {
    rikc::forward_map(*c.chain, c.task->space(), part.path->configuration(psi), f);
    EXPECT_LT((f - x).norm(), 1e-10);
  }
  for (int i = 1; i < 10; ++i) {
    rikc::forward_map(*c.chain, c.task->space(), part.path->configuration(part.path->lower_bound() + 0.1 * i * part.path->length()), f);
    EXPECT_LT((f - x).norm(), 1e-6);
  }
  const auto none = tracer.try_trace(x, q0, nullptr, TerminationCondition::after_seconds(0.0));
  EXPECT_EQ(none.status, selfmotion::TraceStatus::kTerminated);
  EXPECT_FALSE(none.path);
}

TEST(Termination, AStoppedDeformationReturnsItsLastIterateLabelledTerminated) {
  const auto c = load("ch3_task1");
  const auto initial = task1_path(c);
  const auto full = deform::deform_path(*c.chain, *c.task, initial, c.deform);
  ASSERT_EQ(full.status, deform::DeformStatus::kConverged) << full.message;
  const auto part = deform::deform_path(*c.chain, *c.task, initial, c.deform, TerminationCondition::after_polls(3));
  EXPECT_EQ(part.status, deform::DeformStatus::kTerminated) << part.message;
  EXPECT_FALSE(part.converged);
  ASSERT_FALSE(part.path.empty());
  EXPECT_NEAR(part.path.front().t, 0.0, 1e-12);
  EXPECT_NEAR(part.path.back().t, 1.0, 1e-12);
  EXPECT_TRUE(std::isfinite(part.cost));
  EXPECT_GE(part.cost, full.cost - 1e-9 * full.cost);  // it stopped on the way down
  EXPECT_LE(part.cost, part.cost_initial + 1e-12);
  EXPECT_LT(part.iterations, full.iterations);
  EXPECT_NE(part.message.find("terminated"), std::string::npos) << part.message;
}

TEST(Termination, AStoppedRoadmapIsMarkedIncomplete) {
  const auto c = load("ch3_general");
  const auto model = arms::bifurcation_model_for(*c.chain, c.task->space());
  const auto r = roadmap::build_roadmap(*c.chain, *c.task, *model, {}, TerminationCondition::after_polls(4));
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.graph, nullptr);
  EXPECT_TRUE(roadmap::build_roadmap(*c.chain, *c.task, *model).complete);
}

TEST(Termination, ASolveStoppedInStepOneCertifiesNothing) {
  const auto c = load("ch3_task1");
  const auto r = solve(io::make_problem(c), c.bb, {TerminationCondition::after_polls(1), {}});
  EXPECT_EQ(r.stop, SolveStop::kTerminated);
  EXPECT_EQ(r.terminated_in, "step 1");
  EXPECT_FALSE(r.certified);
  EXPECT_FALSE(r.certified_without_left);
  EXPECT_TRUE(std::isinf(r.best_cost));
  EXPECT_EQ(r.lower_bound_not_deformed, 0.0);  // nothing bounded: every class may still be the best
}

TEST(Termination, ADynamicProgramStoppedInItsGridHasNoGridPath) {
  const auto c = load("ch3_general");
  const auto r = dynamic_programming(io::make_problem(c), c.bb, c.dp, {TerminationCondition::after_polls(50), {}});
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.deformed);
  EXPECT_TRUE(r.grid_path.empty());
  EXPECT_TRUE(std::isinf(r.grid_cost));
}

}  // namespace
}  // namespace bb::global
