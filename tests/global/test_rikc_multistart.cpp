// The multi-start baseline on the 3R-VSA (global/rikc_multistart): with periodic ends on the
// gamma = 2 crank its seeds are closed by the bi-directional planner and deformed; the best of 8
// seeds reaches the certified optimum of the route solve (7.9077, the test of rikc_route_solver)
// on both elbows, and no seed beats it: the baseline is the certificate's cross-check. Free ends
// and bad ends are refused or run by name.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "core/error.hpp"
#include "arms/planar_3r_vsa/rikc_self_motion_manifolds.hpp"
#include "global/rikc_multistart.hpp"
#include "io/config.hpp"

namespace bb::global {
namespace {

io::Config crank2() { return io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/ch4_crank_gamma2.yaml"); }

// 7.9077: the optimum converged in the nodes (7.9068 at the default task error threshold from the
// route solve, 7.9071 from the bi-directional cycle): 2e-3 as in the route solve's test. No local
// optimum may lie below it by more than that, or the certificate would be wrong.
TEST(RikcMultistart, ItsBestCyclesOnTheCrankAreTheCertifiedOptimumOnBothElbows) {
  const auto c = crank2();
  MultistartOptions ms;
  ms.seeds = 8;
  const auto r = rikc_multistart(*c.chain, *c.task, c.deform, ms);
  EXPECT_EQ(r.seeds, 8);
  EXPECT_EQ(r.completed, 8);  // every seed closed by the bi-directional planner
  EXPECT_GE(r.deformed, 6);
  EXPECT_NEAR(r.best_cost, 7.9077, 2e-3);
  ASSERT_FALSE(r.distinct_optima.empty());
  double up = 0.0, down = 0.0;
  for (const auto& o : r.distinct_optima) {
    EXPECT_GE(o.cost, 7.9077 - 2e-3) << o.route;
    EXPECT_EQ(o.route.substr(o.route.find("turns")), "turns 0 0 0") << o.route;  // the crank circles outside the base
    if (o.route.rfind("elbow up", 0) == 0 && up == 0.0) up = o.cost;
    if (o.route.rfind("elbow down", 0) == 0 && down == 0.0) down = o.cost;
  }
  EXPECT_NEAR(up, down, 1e-6 * up);  // the mirror symmetry: the same best cycle on both elbows
  ASSERT_FALSE(r.best_path.empty());
  EXPECT_EQ(r.best_path.front().t, 0.0);
  EXPECT_EQ(r.best_path.back().t, 1.0);
  EXPECT_LT((r.best_path.back().q - r.best_path.front().q).norm(), 1e-6);  // closed
}

// With 1000 seeds the first lies 1/2000 of the psi range from a bound of its feasible path, next to
// a compliance limit: the bi-directional planner's trial steps went past q_c = 0 there and the
// actuator map threw out of the whole baseline (the session 14 bug). Now such a half stops as at a
// limit and the seed counts as not closed. A budget of 1 s runs the first seeds only.
TEST(RikcMultistart, ASeedNextToACompliancePathBoundDoesNotEndTheBaseline) {
  const auto c = crank2();
  MultistartOptions ms;
  ms.seeds = 1000;
  ms.time_budget = 1.0;
  const auto r = rikc_multistart(*c.chain, *c.task, c.deform, ms);
  EXPECT_TRUE(r.terminated);
  EXPECT_GE(r.seeds, 1);
  EXPECT_LE(r.completed, r.seeds);
}

// Fixed ends (the thesis's start at both ends): the seeds at t = 1/2 joined to it by the
// bi-directional planner through a via point. The route solve with these ends certifies 7.93943
// (docs/reproduction.md): the best seed reaches it (2e-3, the nodes' tolerance as above) and none
// lies below it; every optimum starts and ends at the fixed configuration.
TEST(RikcMultistart, FixedEndsJoinTheSeedsToTheFixedConfigurationAndReachTheFixedOptimum) {
  auto c = crank2();
  c.deform.boundary = deform::PathBoundary::kFixedStart;  // (the config's start, projected onto the task)
  const JointVector q = *io::make_problem(c).ends().start;
  c.deform.boundary = deform::PathBoundary::kFixed;
  MultistartOptions ms;
  ms.seeds = 6;
  const auto r = rikc_multistart(*c.chain, *c.task, c.deform, ms, {}, {c.deform.boundary, q, q});
  // a seed on a feasible path at t = 1/2 that no path from the fixed start reaches is not joined
  // (3 of the 6 measured)
  EXPECT_GE(r.completed, 2);
  EXPECT_GE(r.deformed, 2);
  EXPECT_NEAR(r.best_cost, 7.9394, 2e-3);
  const arms::RikcSelfMotionManifolds m(*c.chain);
  TaskVector x0;
  c.task->evaluate(0.0, x0);
  const auto pose = m.elbow_of(Vector2(x0[0], x0[1]), Eigen::Vector3d(q[0], q[1], q[2]));
  ASSERT_TRUE(pose.has_value());
  for (const auto& o : r.distinct_optima) {
    EXPECT_GE(o.cost, 7.9394 - 2e-3) << o.route;
    EXPECT_EQ(o.route.rfind("elbow " + arms::to_string(*pose), 0), 0u) << o.route;  // the fixed configuration's pose
  }
  ASSERT_FALSE(r.best_path.empty());
  EXPECT_LT((r.best_path.front().q - q).norm(), 1e-9);
  EXPECT_LT((r.best_path.back().q - q).norm(), 1e-9);
  // one fixed end: the seeds at the other end, its cost no more than with both ends fixed
  c.deform.boundary = deform::PathBoundary::kFixedStart;
  const auto from = rikc_multistart(*c.chain, *c.task, c.deform, ms, {}, {c.deform.boundary, q, {}});
  EXPECT_GE(from.deformed, 2);
  EXPECT_LE(from.best_cost, r.best_cost + 2e-3);
  ASSERT_FALSE(from.best_path.empty());
  EXPECT_LT((from.best_path.front().q - q).norm(), 1e-9);
}

TEST(RikcMultistart, OtherEndsAndOtherTasksAreRefusedByName) {
  auto c = crank2();
  MultistartOptions ms;
  ms.seeds = 2;
  const auto expect_refusal = [&](const rikc::EndConditions& ends, const std::string& key) {
    try {
      (void)rikc_multistart(*c.chain, *c.task, c.deform, ms, {}, ends);
      ADD_FAILURE() << "accepted (expected an error naming " << key << ")";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  c.deform.boundary = deform::PathBoundary::kFixedStart;
  const JointVector q = *io::make_problem(c).ends().start;
  c.deform.boundary = deform::PathBoundary::kFixed;
  expect_refusal({c.deform.boundary, {}, q}, "start: required");
  expect_refusal({c.deform.boundary, q, {}}, "end: required");
  JointVector bad = q;
  bad[4] = 0.0005;  // a compliance below its limit 0.001
  expect_refusal({c.deform.boundary, q, bad}, "end: the fixed configuration at t = 1");
  // the other elbow pose at t = 1: the same psi on the elbow-down kinematic configuration
  const arms::RikcSelfMotionManifolds m(*c.chain);
  TaskVector x1;
  c.task->evaluate(1.0, x1);
  const auto pose = m.elbow_of(Vector2(x1[0], x1[1]), Eigen::Vector3d(q[0], q[1], q[2]));
  ASSERT_TRUE(pose.has_value());
  JointVector other(6);
  const auto flip = *pose == arms::Elbow::kUp ? arms::Elbow::kDown : arms::Elbow::kUp;
  bool found = false;  // a feasible configuration of the other pose at t = 1
  for (int k = 0; k < 720 && !found; ++k) found = m.configuration(x1, flip, -3.14159 + k * 6.2831 / 720, other) && m.within_limits(other);
  ASSERT_TRUE(found);
  expect_refusal({c.deform.boundary, q, other}, "different elbow poses");
  c.deform.boundary = deform::PathBoundary::kPeriodic;
  ms.seeds = 0;
  EXPECT_THROW((void)rikc_multistart(*c.chain, *c.task, c.deform, ms), InvalidInput);
  auto y = YAML::LoadFile(std::string(BBPLAN_SOURCE_DIR) + "/experiments/ch4_crank_gamma2.yaml");
  y["task"]["motion"]["radius"] = 0.02;
  y["task"]["motion"]["center"][0] = 0.1;  // starts at |p| = 0.12, inside the dexterous W-sheet's inner edge 0.14
  const auto off = io::parse_config(y, "crank near the base");
  ms.seeds = 2;
  try {
    (void)rikc_multistart(*off.chain, *off.task, off.deform, ms);
    ADD_FAILURE() << "a start outside the dexterous W-sheet accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("at t = 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bb::global
