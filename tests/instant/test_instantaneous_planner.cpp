// The instantaneous planner on the thesis's Ch. 2 runs (Sec. 2.5.3, 2.6.1) and on properties that
// hold for any run: exactness, event location, convergence, reversibility, pre-saturation.
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>

#include "common/thesis_runs.hpp"
#include "rikc/forward_map.hpp"

namespace bb::instant {
namespace {

using testing::chapter2_runs;

const testing::ThesisRun& run_named(const std::vector<testing::ThesisRun>& runs, const std::string& name) {
  for (const auto& r : runs)
    if (r.name == name) return r;
  throw std::runtime_error("no run " + name);
}

// Figs. 2.5-2.8: the four actuator-norm runs complete, exactly, touching no limit.
TEST(InstantaneousPlanner, ActuatorNormRunsOfChapter2CompleteWithoutLimits) {
  const auto runs = chapter2_runs();
  for (const auto& run : runs) {
    if (run.criterion != rikc::Criterion::kActuatorVelocity) continue;
    const auto r = testing::plan(run);
    EXPECT_TRUE(r.completed()) << run.name << ": " << r.message;
    EXPECT_DOUBLE_EQ(r.t_end, 1.0) << run.name;
    EXPECT_LT(r.max_task_error, 1e-8) << run.name;  // (2.34) < 1e-16, docs/errata.md §6
    EXPECT_TRUE(r.events.empty()) << run.name;
    EXPECT_GT(r.cost, 0.0);
    // every stored sample realises the task, and stays inside the compliance limits
    for (const auto& s : r.samples)
      for (int i = run.chain.kinematic_joints(); i < run.chain.joint_coordinates(); ++i) {
        EXPECT_GT(s.q[i], run.chain.lower_limit(i));
        EXPECT_LT(s.q[i], run.chain.upper_limit(i));
      }
  }
}

// Fig. 2.9: with W = I joint 3's compliance saturates at its minimum near t = 0.037, is released
// near t = 0.570, and the path terminates near t = 0.659 as J becomes singular (Fig. 2.10).
// Saturation and termination agree with the thesis within the rounding of its printed digits
// (+-0.0005). The release is 0.0026 earlier than printed: docs/reproduction.md explains why (it is
// a property of the task alone, see the next test, and converged to 1e-7); the bound 0.003 records
// that known discrepancy, not a tolerance of the method.
TEST(InstantaneousPlanner, JointNormRunOfChapter2SaturatesReleasesAndTerminates) {
  const auto runs = chapter2_runs();
  const auto& run = run_named(runs, "ch2_5r_general_joint");
  const auto r = testing::plan(run);
  ASSERT_FALSE(r.completed());
  EXPECT_TRUE(r.reason == TerminationReason::kSingular || r.reason == TerminationReason::kStepUnderflow) << r.message;
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].kind, LimitEvent::Kind::kSaturate);
  EXPECT_EQ(run.chain.coordinate_name(r.events[0].coordinate), "qc3");
  EXPECT_FALSE(r.events[0].upper);
  EXPECT_NEAR(r.events[0].t, 0.037, 0.0005);
  EXPECT_EQ(r.events[1].kind, LimitEvent::Kind::kRelease);
  EXPECT_EQ(run.chain.coordinate_name(r.events[1].coordinate), "qc3");
  EXPECT_NEAR(r.events[1].t, 0.570, 0.003);
  EXPECT_NEAR(r.t_end, 0.659, 0.0005);
  EXPECT_LT(r.max_task_error, 1e-8);
  // while saturated the compliance sits exactly on its limit
  for (const auto& s : r.samples)
    if (s.t > r.events[0].t + 1e-9 && s.t < r.events[1].t - 1e-9) {
      EXPECT_EQ(s.q[7], 0.001);
    }
  // the condition number rises sharply at the end (Fig. 2.10)
  EXPECT_GT(r.samples.back().condition, 1e3 * r.samples.front().condition);
}

// With one degree of redundancy and one coordinate saturated, the joint path is unique: the release
// and the termination do not depend on where the path started.
TEST(InstantaneousPlanner, ReleaseAndTerminationOfTheJointNormRunAreIndependentOfTheStart) {
  auto runs = chapter2_runs();
  auto run = run_named(runs, "ch2_5r_general_joint");
  const auto a = testing::plan(run);
  run.printed_start[1] = -135.6 * std::numbers::pi / 180;  // docs/errata.md §10's reading of the misprint
  const auto b = testing::plan(run);
  ASSERT_EQ(a.events.size(), 2u);
  ASSERT_EQ(b.events.size(), 2u);
  EXPECT_GT(std::abs(a.events[0].t - b.events[0].t), 1e-4);  // the saturation does depend on the start
  EXPECT_NEAR(a.events[1].t, b.events[1].t, 1e-6);
  EXPECT_NEAR(a.t_end, b.t_end, 1e-6);
}

// Halving the step and tightening the tolerances hundredfold moves the events by less than the
// event tolerance (1e-7) plus the integration error: the located times are converged.
TEST(InstantaneousPlanner, EventTimesAreConverged) {
  const auto runs = chapter2_runs();
  const auto& run = run_named(runs, "ch2_5r_general_joint");
  const auto coarse = testing::plan(run);
  InstantaneousOptions fine;
  fine.max_step = 2.5e-3;
  fine.relative_tolerance = 1e-11;
  fine.absolute_tolerance = 1e-13;
  fine.event_tolerance = 1e-9;
  const auto r = testing::plan(run, fine);
  ASSERT_EQ(r.events.size(), coarse.events.size());
  for (size_t i = 0; i < r.events.size(); ++i) EXPECT_NEAR(r.events[i].t, coarse.events[i].t, 2e-7);
  EXPECT_NEAR(r.t_end, coarse.t_end, 1e-6);
}

// The velocity field is smooth and the path regular: planning backward from the end of a path
// returns to its start.
TEST(InstantaneousPlanner, BackwardPlanningRetracesAForwardPath) {
  const auto runs = chapter2_runs();
  const auto& run = run_named(runs, "ch2_5r_general_actuator");
  const auto forward = testing::plan(run);
  ASSERT_TRUE(forward.completed());
  InstantaneousOptions back;
  back.criterion = run.criterion;
  back.t_start = 1.0;
  back.t_stop = 0.0;
  InstantaneousPlanner planner(run.chain, run.task, back);
  const auto backward = planner.plan(forward.samples.back().q);
  ASSERT_TRUE(backward.completed()) << backward.message;
  EXPECT_DOUBLE_EQ(backward.t_end, 0.0);
  // local errors 1e-9 relative over ~200 steps, amplified by the path's sensitivity: 1e-6
  EXPECT_LT((backward.samples.back().q - forward.samples.front().q).norm(), 1e-6);
  EXPECT_NEAR(backward.cost, forward.cost, 1e-6 * forward.cost);
}

// The integrated cost (3.2) agrees with the trapezoidal integral of the sampled G_inst within the
// trapezoid's own error, sum_i h_i^3 / 12 |G''_i|, estimated from second divided differences of the
// samples (a factor 2 covers the estimate's own error).
TEST(InstantaneousPlanner, CostIsTheIntegralOfTheSampledCostRate) {
  const auto runs = chapter2_runs();
  const auto& run = run_named(runs, "ch2_3r_vsa_pull");
  for (double max_step : {5e-3, 1e-3}) {
    InstantaneousOptions o;
    o.max_step = max_step;
    const auto r = testing::plan(run, o);
    const auto& s = r.samples;
    double trapezoid = 0.0, bound = 0.0;
    for (size_t i = 1; i < s.size(); ++i) {
      const double h = s[i].t - s[i - 1].t;
      trapezoid += 0.5 * h * (s[i].cost_rate + s[i - 1].cost_rate);
      const size_t j = std::clamp<size_t>(i, 1, s.size() - 2);  // centre of a three-point stencil
      const double d1 = (s[j + 1].cost_rate - s[j].cost_rate) / (s[j + 1].t - s[j].t);
      const double d0 = (s[j].cost_rate - s[j - 1].cost_rate) / (s[j].t - s[j - 1].t);
      const double second = 2.0 * (d1 - d0) / (s[j + 1].t - s[j - 1].t);
      bound += h * h * h / 12.0 * std::abs(second);
    }
    EXPECT_LT(std::abs(trapezoid - r.cost), 2.0 * bound + 1e-12) << "max_step " << max_step;
    EXPECT_GT(bound, 0.0);
  }
}

// Pre-saturation (the boundary-edge planner): a coordinate held at its limit from the start stays
// there, and the path is then unique (r = 1 less one coordinate).
TEST(InstantaneousPlanner, PresaturatedCoordinateStaysOnItsLimit) {
  const auto runs = chapter2_runs();
  const auto& run = run_named(runs, "ch2_5r_general_joint");
  const auto full = testing::plan(run);
  ASSERT_EQ(full.events.size(), 2u);
  // start from the sample where qc3 first sits on its limit
  const PathSample* at_limit = nullptr;
  for (const auto& s : full.samples)
    if (s.q[7] == 0.001) {
      at_limit = &s;
      break;
    }
  ASSERT_NE(at_limit, nullptr);
  InstantaneousOptions o;
  o.criterion = run.criterion;
  o.t_start = at_limit->t;
  o.t_stop = 1.0;
  o.presaturated = {{7, false}};
  InstantaneousPlanner planner(run.chain, run.task, o);
  const auto r = planner.plan(at_limit->q);
  for (const auto& s : r.samples) EXPECT_EQ(s.q[7], 0.001);
  EXPECT_TRUE(r.events.empty());
  EXPECT_GT(r.t_end, full.events[1].t);  // it passes the release time, held
  EXPECT_LT(r.max_task_error, 1e-8);
}

TEST(InstantaneousPlanner, RigidArmFollowsAKinematicTask) {
  const rikc::PlanarChain chain = rikc::chapter3_arm();
  TwistVector a(2), b(2);
  a << 0.55, 0.2;
  b << 0.3, 0.5;
  const rikc::TaskManipulationPath task(rikc::TaskSpace{rikc::TaskKind::kParticlePlanar, false},
                                        std::make_shared<rikc::LinearMotion>(a, b), nullptr);
  const auto start = project_onto_task(chain, task, 0.0, testing::joint_vector({0.2, 1.0, 0.8}), {.tolerance = 10.0});
  InstantaneousPlanner planner(chain, task, {});
  const auto r = planner.plan(start.q);
  EXPECT_TRUE(r.completed()) << r.message;
  EXPECT_LT(r.max_task_error, 1e-8);
}

TEST(InstantaneousPlanner, RejectsAStartOffTheTaskOrOutsideTheLimits) {
  const auto runs = chapter2_runs();
  const auto& run = run_named(runs, "ch2_5r_general_actuator");
  InstantaneousPlanner planner(run.chain, run.task, {});
  EXPECT_THROW((void)planner.plan(run.printed_start), InvalidInput);  // misses the task by 0.05
  JointVector q = run.printed_start;
  q[5] = 20.0;  // above the VSA's compliance limit
  EXPECT_THROW((void)planner.plan(q), InvalidInput);
}

TEST(StartProjection, MovesThePrintedStartsOntoTheirTasksAndRejectsFarOnes) {
  for (const auto& run : chapter2_runs()) {
    const auto p = project_onto_task(run.chain, run.task, 0.0, run.printed_start);
    EXPECT_LT(p.task_error, 1e-12) << run.name;
    EXPECT_LT(p.distance, 0.03) << run.name;  // all below the default tolerance 0.05
    EXPECT_GT(p.distance, 0.0);
  }
  const auto runs = chapter2_runs();
  JointVector far = runs[0].printed_start;
  far[0] += 0.5;  // half a radian off
  EXPECT_THROW((void)project_onto_task(runs[0].chain, runs[0].task, 0.0, far), InvalidInput);
  EXPECT_NO_THROW((void)project_onto_task(runs[0].chain, runs[0].task, 0.0, far, {.tolerance = 5.0}));
}

TEST(StartProjection, RejectsUnreachableTaskPoints) {
  const rikc::PlanarChain chain = rikc::chapter3_arm();
  TwistVector a(2), b(2);
  a << 0.9, 0.5;  // |p| = 1.03 > reach 1
  b << 0.3, 0.5;
  const rikc::TaskManipulationPath task(rikc::TaskSpace{rikc::TaskKind::kParticlePlanar, false},
                                        std::make_shared<rikc::LinearMotion>(a, b), nullptr);
  EXPECT_THROW(check_reachable(chain, task), InvalidInput);
  EXPECT_THROW((void)project_onto_task(chain, task, 0.0, testing::joint_vector({0.2, 0.3, 0.1}), {.tolerance = 10.0}),
               InvalidInput);
}

}  // namespace
}  // namespace bb::instant
