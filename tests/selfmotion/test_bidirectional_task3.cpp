// The bi-directional planner (3.9)-(3.11) on Task 3 of Sec. 3.7.2 (experiments/ch3_task3.yaml):
// from the midpoint of a coregular self-motion branch at t = 0, three joint paths in three
// different homotopy classes (Fig. 3.13): the direct one, and one through an intermediate point on
// each of the two singularity connection paths (link 1 pointing at the tip: twists 1 and 2
// dependent; the thesis's "twists 1 and 3" is a slip, docs/reproduction.md).
#include <gtest/gtest.h>

#include <cstdio>

#include <numbers>

#include "instant/bidirectional_planner.hpp"
#include "io/config.hpp"
#include "rikc/forward_map.hpp"
#include "selfmotion/singular_branches.hpp"

namespace bb::selfmotion {
namespace {

constexpr double kPi = std::numbers::pi;

struct Crossings {
  int up = 0, down = 0;  ///< signed crossings of the wrist-up (q3 > 0) and wrist-down connection paths
};

// beta = q1 - angle(p) passes through 0 (mod 2 pi) where link 1 points at the tip: the joint path
// crosses a singularity connection path, the wrist-up one when q3 > 0 there.
Crossings count_crossings(const rikc::TaskManipulationPath& task, const std::vector<instant::PathSample>& samples) {
  Crossings c;
  double prev = 0.0;
  for (size_t i = 0; i < samples.size(); ++i) {
    TaskVector x;
    task.evaluate(samples[i].t, x);
    const double beta = wrap_angle(samples[i].q[0] - std::atan2(x[1], x[0]));
    if (i > 0 && std::abs(beta - prev) < 1.0 && ((beta > 0) != (prev > 0))) {
      const int sign = beta > prev ? 1 : -1;
      (wrap_angle(samples[i].q[2]) > 0 ? c.up : c.down) += sign;
    }
    prev = beta;
  }
  return c;
}

// The configuration on a connection path at time t: link 1 along p, the (l2, l3) pair reaching the
// tip with its wrist up (+1) or down (-1).
JointVector on_connection_path(const rikc::TaskManipulationPath& task, double t, int wrist) {
  const double l1 = 0.4, l2 = 1.0 / 3.0, l3 = 4.0 / 15.0;
  TaskVector x;
  task.evaluate(t, x);
  const double d = x.norm() - l1;
  const double q3 = wrist * std::acos((d * d - l2 * l2 - l3 * l3) / (2 * l2 * l3));
  JointVector q(3);
  q << std::atan2(x[1], x[0]), -std::atan2(l3 * std::sin(q3), l2 + l3 * std::cos(q3)), q3;
  return q;
}

TEST(BidirectionalPlanner, TaskThreeHasThreeHomotopyClassesFromOneStart) {
  const io::Config config = io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/ch3_task3.yaml");
  const auto& chain = *config.chain;
  const auto& task = *config.task;
  SelfMotionTracer tracer(chain, task.space());
  // the coregular self-motion at each end: a figure-eight through q_s = [angle(p), 0, pi]
  std::vector<JointVector> middle[2];
  for (int end = 0; end < 2; ++end) {
    TaskVector x;
    task.evaluate(end, x);
    ASSERT_NEAR(x.norm(), 7.0 / 15.0, 1e-12);
    JointVector q_s(3);
    q_s << std::atan2(x[1], x[0]), 0.0, kPi;
    const SingularBranches b = trace_branches(tracer, x, q_s);
    ASSERT_EQ(b.branches.size(), 2u);
    for (const auto& branch : b.branches) middle[end].push_back(branch.configuration(0.5 * branch.length()));
  }
  instant::BidirectionalPlanner planner(chain, task, {.criterion = config.planner.criterion});
  const JointVector& start = middle[0][0];
  // direct: to the lobe of the end it reaches without crossing
  const auto direct = planner.connect(0.0, start, 1.0, middle[1][0]);
  ASSERT_TRUE(direct.met) << direct.message;
  const Crossings c0 = count_crossings(task, direct.samples);
  EXPECT_EQ(c0.up, 0);
  EXPECT_EQ(c0.down, 0);
  // to the other lobe (its lift one turn of q3 lower) through each connection path at t = 0.5
  JointVector other = middle[1][1];
  other[2] -= 2 * kPi;
  const auto up = planner.connect_via(0.0, start, 0.5, on_connection_path(task, 0.5, +1), 1.0, other);
  const auto down = planner.connect_via(0.0, start, 0.5, on_connection_path(task, 0.5, -1), 1.0, other);
  ASSERT_TRUE(up.met) << up.message;
  ASSERT_TRUE(down.met) << down.message;
  const Crossings cu = count_crossings(task, up.samples), cd = count_crossings(task, down.samples);
  EXPECT_EQ(std::abs(cu.up), 1);
  EXPECT_EQ(cu.down, 0);
  EXPECT_EQ(cd.up, 0);
  EXPECT_EQ(std::abs(cd.down), 1);
  // the same start, the same first motion (the planners start without steering, s(0) = 0)
  for (const auto* r : {&direct, &up, &down}) {
    EXPECT_LT((r->samples.front().q - start).norm(), 1e-6);  // the branch midpoint is a spline value: on the task to ~1e-8, then corrected
    EXPECT_LT(r->max_task_error, 1e-8);
    EXPECT_GT(r->cost, 0.0);
  }
}

// (3.11): the joined path is continuous at the meeting time, ends at both given configurations,
// realises the task everywhere, and its cost is that of a smooth path (no jump at the join).
TEST(BidirectionalPlanner, JoinedPathIsContinuousAndExact) {
  const io::Config config = io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/ch3_task1.yaml");
  const auto& chain = *config.chain;
  const auto& task = *config.task;
  const auto start = instant::project_onto_task(chain, task, 0.0, *config.start, config.projection);
  instant::InstantaneousPlanner forward(chain, task, config.planner);
  const auto reference = forward.plan(start.q);
  ASSERT_TRUE(reference.completed());
  // connect the start to the end of the instantaneous path, moved along its self-motion
  TaskVector x1;
  task.evaluate(1.0, x1);
  SelfMotionTracer tracer(chain, task.space(), {.max_arc_length = 0.5, .both_directions = false});
  const SelfMotionPath end = tracer.trace(x1, reference.samples.back().q);
  instant::BidirectionalPlanner planner(chain, task, {.criterion = config.planner.criterion});
  // an end 0.2 along the self-motion from where the free path ends (0.4 is too far: the halves
  // then miss each other, which the planner reports with met = false)
  const JointVector target = end.configuration(0.2);
  const auto r = planner.connect(0.0, start.q, 1.0, target);
  ASSERT_TRUE(r.met) << r.message;
  EXPECT_LT(r.gap, 1e-6);
  EXPECT_LT(r.max_task_error, 1e-8);
  EXPECT_LT((r.samples.front().q - start.q).norm(), 1e-12);
  EXPECT_LT((r.samples.back().q - target).norm(), 1e-6);  // the target is a spline value, corrected onto the task
  double largest_jump = 0.0;
  for (size_t i = 1; i < r.samples.size(); ++i)
    largest_jump = std::max(largest_jump, (r.samples[i].q - r.samples[i - 1].q).norm() /
                                              std::max(r.samples[i].t - r.samples[i - 1].t, 1e-12));
  EXPECT_LT(largest_jump, 50.0);  // finite joint speed everywhere, the join included
  EXPECT_GT(r.cost, reference.cost);  // the free instantaneous path is the cheaper here
}

// The coupled integration stops 1e-4 of the half interval short of the middle time, where the
// steering's rate 1 / (T - 2 tau) is unbounded, and one Euler step with the steered velocities closes
// the rest: the gap they leave is second order in that step (1e-4 of it would leave ~1e-4 of the
// gap unsteered, the first order). On the three Ch. 3 tasks, from the
// start and from the instantaneous path's middle sample to ends 0.05 to 0.25 along the end's
// self-motion, every connection that meets leaves a gap below 1e-10 (30 met, gaps at most 3.8e-12;
// meet_tolerance 1e-6), on the task to 1e-8.
TEST(BidirectionalPlanner, TheLastStretchLeavesAGapFarBelowTheMeetTolerance) {
  int met = 0;
  double worst_gap = 0.0;
  for (int n = 1; n <= 3; ++n) {
    const io::Config config = io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/ch3_task" + std::to_string(n) + ".yaml");
    const auto& chain = *config.chain;
    const auto& task = *config.task;
    const auto start = instant::project_onto_task(chain, task, 0.0, *config.start, config.projection);
    instant::InstantaneousPlanner forward(chain, task, config.planner);
    const auto reference = forward.plan(start.q);
    if (!reference.completed()) continue;
    TaskVector x1;
    task.evaluate(1.0, x1);
    SelfMotionTracer tracer(chain, task.space(), {.max_arc_length = 0.5, .both_directions = false});
    const SelfMotionPath end = tracer.trace(x1, reference.samples.back().q);
    instant::BidirectionalPlanner planner(chain, task, {.criterion = config.planner.criterion});
    for (const double along : {0.05, 0.1, 0.15, 0.2, 0.25}) {
      const JointVector target = end.configuration(along);
      const auto& middle = reference.samples[reference.samples.size() / 2];
      for (const bool from_start : {true, false}) {
        const auto r = from_start ? planner.connect(0.0, start.q, 1.0, target) : planner.connect(middle.t, middle.q, 1.0, target);
        if (!r.met) continue;
        ++met;
        worst_gap = std::max(worst_gap, r.gap);
        EXPECT_LT(r.gap, 1e-10) << "task " << n << " along " << along;
        EXPECT_LT(r.max_task_error, 1e-8);
      }
    }
  }
  std::printf("%d connections met, gaps at most %.3g\n", met, worst_gap);
  EXPECT_GE(met, 20);
}

}  // namespace
}  // namespace bb::selfmotion
