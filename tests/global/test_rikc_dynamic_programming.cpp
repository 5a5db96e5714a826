// The dynamic-programming baseline on the 3R-VSA (global/rikc_dynamic_programming): its grid path
// realises the task inside the limits and is the cheapest on its grid (no change of one sample
// makes it cheaper; the step cost written out here); its ends hold what deform.boundary asks
// (closed, fixed at the given configurations); the modes agree where they must (exactly, on the
// same grid: free <= fixed start <= periodic, and both ends fixed at the periodic optimum's start is
// the periodic optimum) on random cranks; deformed it reaches the route solve's certified optima
// (gamma = 2 and 10) and never lies below them.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "arms/planar_3r_vsa/rikc_self_motion_manifolds.hpp"
#include "common/random_crank.hpp"
#include "core/error.hpp"
#include "global/rikc_dynamic_programming.hpp"
#include "io/config.hpp"
#include "rikc/actuator_map.hpp"
#include "rikc/forward_map.hpp"

namespace bb::global {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

io::Config crank(const std::string& name) { return io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/" + name + ".yaml"); }

rikc::EndConditions ends_of(deform::PathBoundary b, const std::optional<JointVector>& start = {},
                            const std::optional<JointVector>& end = {}) {
  return {b, start, end};
}

// (3.2) on a step, written out: angles linear by the nearest turn, compliances log-linear, W at the middle
double step_cost(const io::Config& c, const JointVector& qa, const JointVector& qb, double dt) {
  JointVector qm(6), qd(6);
  for (int i = 0; i < 6; ++i) {
    const double d = i < 3 ? std::remainder(qb[i] - qa[i], kTwoPi) : std::log(qb[i] / qa[i]);
    qm[i] = i < 3 ? qa[i] + 0.5 * d : std::sqrt(qa[i] * qb[i]);
    qd[i] = i < 3 ? d / dt : qm[i] * d / dt;
  }
  JointMatrix W;
  rikc::weighting_matrix(*c.chain, c.deform.criterion, qm, W);
  return 0.5 * qd.dot(W * qd) * dt;
}

// The grid path: one sample per slice, on the task and inside the limits, its cost the sum of its
// steps; no sample can move to another feasible grid state of its slice (same elbow, within the
// joint step of both neighbours) and lower the sum (1e-12 relative: sums of the same doubles).
void expect_cheapest_grid_path(const io::Config& c, const DpResult& r, const DpOptions& dp, bool periodic) {
  const auto& g = r.grid_path;
  ASSERT_EQ(static_cast<int>(g.size()), dp.times);
  const arms::RikcSelfMotionManifolds m(*c.chain);
  double sum = 0.0, worst = 0.0;
  for (size_t k = 0; k < g.size(); ++k) {
    TaskVector x, f, e;
    c.task->evaluate(g[k].t, x);
    rikc::forward_map(*c.chain, c.task->space(), g[k].q, f);
    rikc::task_difference(c.task->space(), f, x, e);
    worst = std::max(worst, e.norm());
    EXPECT_TRUE(m.within_limits(g[k].q)) << "t = " << g[k].t;
    if (k > 0) {
      EXPECT_NEAR(g[k].t - g[k - 1].t, 1.0 / (dp.times - 1), 1e-15);
      for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(g[k].q[i] - g[k - 1].q[i]), dp.max_joint_step + 1e-12);  // continued, no 2 pi jumps
      sum += step_cost(c, g[k - 1].q, g[k].q, g[k].t - g[k - 1].t);
    }
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_NEAR(sum, r.grid_cost, 1e-12 * sum);
  const int K = static_cast<int>(std::ceil(kTwoPi / dp.spacing - 1e-9));
  for (size_t k = 1; k + 1 < g.size(); ++k) {
    TaskVector x;
    c.task->evaluate(g[k].t, x);
    const auto pose = m.elbow_of(Vector2(x[0], x[1]), Eigen::Vector3d(g[k].q[0], g[k].q[1], g[k].q[2]));
    ASSERT_TRUE(pose.has_value()) << "t = " << g[k].t;
    const double here = step_cost(c, g[k - 1].q, g[k].q, g[k].t - g[k - 1].t) + step_cost(c, g[k].q, g[k + 1].q, g[k + 1].t - g[k].t);
    for (int cell = 0; cell < K; ++cell) {
      JointVector q(6);
      if (!m.configuration(x, *pose, -std::numbers::pi + cell * kTwoPi / K, q) || !m.within_limits(q)) continue;
      bool near = true;
      for (int i = 0; i < 3; ++i)
        near = near && std::abs(std::remainder(q[i] - g[k - 1].q[i], kTwoPi)) <= dp.max_joint_step &&
               std::abs(std::remainder(g[k + 1].q[i] - q[i], kTwoPi)) <= dp.max_joint_step;
      if (!near) continue;
      const double there = step_cost(c, g[k - 1].q, q, g[k].t - g[k - 1].t) + step_cost(c, q, g[k + 1].q, g[k + 1].t - g[k].t);
      EXPECT_GE(there, here - 1e-12 * here) << "t = " << g[k].t << ", cell " << cell;
    }
  }
  if (periodic) {  // the end is the start plus whole turns, exactly
    const JointVector d = g.back().q - g.front().q;
    for (int i = 0; i < 6; ++i) EXPECT_EQ(d[i], i < 3 ? kTwoPi * std::round(d[i] / kTwoPi) : 0.0) << i;
  }
}

// A coarse grid (51 times, 0.05 rad) so that the one-sample check stays fast.
TEST(RikcDynamicProgramming, ItsCrankCycleIsTheCheapestOnItsGridAndDeformsToTheCertifiedOptimum) {
  const auto c = crank("ch4_crank_gamma2");
  DpOptions dp;
  dp.times = 51;
  dp.spacing = 0.05;
  const auto r = rikc_dynamic_programming(*c.chain, *c.task, c.deform, ends_of(c.deform.boundary), dp);
  expect_cheapest_grid_path(c, r, dp, true);
  ASSERT_TRUE(r.deformed);
  // 7.9077 +- 2e-3: the certified optimum converged in the nodes (the route solve's test and tolerance)
  EXPECT_NEAR(r.cost, 7.9077, 2e-3);
  EXPECT_GE(r.cost, 7.9077 - 2e-3);
  EXPECT_EQ(r.route.substr(r.route.find("turns")), "turns 0 0 0") << r.route;
  EXPECT_LT((r.path.back().q - r.path.front().q).norm(), 1e-6);  // closed
}

// gamma = 10 (the thesis's 32.23, certified at 32.2328 by the route solve): the cycle turns q_p3
// once and crosses singularity branches, which the grid passes only because a step is not checked
// between its ends (the header says why).
TEST(RikcDynamicProgramming, TheGamma10CrankReachesTheCertifiedOptimumTurningTheDistalJointOnce) {
  const auto c = crank("ch4_crank_gamma10");
  const auto r = rikc_dynamic_programming(*c.chain, *c.task, c.deform, ends_of(c.deform.boundary), DpOptions{});
  ASSERT_TRUE(r.deformed);
  EXPECT_NEAR(r.cost, 32.2328, 2e-3);
  EXPECT_EQ(r.route.substr(r.route.find("turns")), "turns 0 0 1") << r.route;
}

// Fixed ends: the grid path starts and ends at the given configurations, exactly; the thesis's start
// at both ends costs more than the periodic optimum (7.93943 from the route solve with fixed ends).
TEST(RikcDynamicProgramming, FixedEndsHoldTheirConfigurations) {
  auto c = crank("ch4_crank_gamma2");
  c.deform.boundary = deform::PathBoundary::kFixedStart;  // (the config's start, projected onto the task)
  const auto start = io::make_problem(c).ends().start;
  ASSERT_TRUE(start.has_value());
  c.deform.boundary = deform::PathBoundary::kFixed;
  const auto r = rikc_dynamic_programming(*c.chain, *c.task, c.deform, ends_of(c.deform.boundary, start, start), DpOptions{});
  EXPECT_EQ(r.grid_path.front().q, *start);
  EXPECT_EQ(r.grid_path.back().q, *start);
  ASSERT_TRUE(r.deformed);
  EXPECT_NEAR(r.cost, 7.9394, 2e-3);
  EXPECT_LT((r.path.front().q - *start).norm(), 1e-9);
  EXPECT_LT((r.path.back().q - *start).norm(), 1e-9);
}

// On random cranks (fixed seed; gamma log-uniform in [1, 20]) the modes agree where the grid says
// they must: the free problem relaxes the one with a fixed start at the periodic optimum's start,
// which relaxes the periodic one, and fixing both ends there gives the periodic cycle's grid cost.
// 1e-9 relative: the same doubles summed along paths on one grid (t = 1 sampled at x(1) = x(0)
// to rounding).
TEST(RikcDynamicProgramming, ItsEndsAgreeOnRandomCranks) {
  std::mt19937 rng(41);
  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    auto c = testing::random_crank(rng);
    DpOptions dp;
    dp.times = 101;
    dp.spacing = 0.04;
    c.deform.nodes = 25;
    c.deform.arc_half_width = 0.5;
    c.deform.boundary = deform::PathBoundary::kPeriodic;
    const auto periodic = rikc_dynamic_programming(*c.chain, *c.task, c.deform, ends_of(c.deform.boundary), dp);
    ASSERT_TRUE(std::isfinite(periodic.grid_cost));
    const JointVector q0 = periodic.grid_path.front().q;
    c.deform.boundary = deform::PathBoundary::kFree;
    const auto free = rikc_dynamic_programming(*c.chain, *c.task, c.deform, ends_of(c.deform.boundary), dp);
    c.deform.boundary = deform::PathBoundary::kFixedStart;
    const auto from = rikc_dynamic_programming(*c.chain, *c.task, c.deform, ends_of(c.deform.boundary, q0), dp);
    c.deform.boundary = deform::PathBoundary::kFixed;
    const auto both = rikc_dynamic_programming(*c.chain, *c.task, c.deform, ends_of(c.deform.boundary, q0, q0), dp);
    const double tol = 1e-9 * periodic.grid_cost;
    EXPECT_LE(free.grid_cost, from.grid_cost + tol);
    EXPECT_LE(from.grid_cost, periodic.grid_cost + tol);
    EXPECT_NEAR(both.grid_cost, periodic.grid_cost, tol);
    EXPECT_EQ(from.grid_path.front().q, q0);
  }
}

TEST(RikcDynamicProgramming, BadEndsAndTasksAreRefusedByName) {
  auto c = crank("ch4_crank_gamma2");
  const auto expect_refusal = [&](const deform::DeformOptions& d, const rikc::EndConditions& e, const DpOptions& dp, const std::string& key) {
    try {
      (void)rikc_dynamic_programming(*c.chain, *c.task, d, e, dp);
      ADD_FAILURE() << "accepted (expected an error naming " << key << ")";
    } catch (const InvalidInput& x) {
      EXPECT_NE(std::string(x.what()).find(key), std::string::npos) << x.what();
    }
  };
  auto d = c.deform;
  d.boundary = deform::PathBoundary::kFixed;
  expect_refusal(d, ends_of(d.boundary), DpOptions{}, "start: required");
  c.deform.boundary = deform::PathBoundary::kFixedStart;
  auto q = *io::make_problem(c).ends().start;
  c.deform.boundary = deform::PathBoundary::kPeriodic;
  expect_refusal(d, ends_of(d.boundary, q), DpOptions{}, "end: required");
  auto bad = q;
  bad[5] = 20.0;  // a compliance past its limit 10
  expect_refusal(d, ends_of(d.boundary, bad, q), DpOptions{}, "start: the fixed configuration at t = 0");
  bad = q;
  bad[1] += 0.3;  // off the task's manifolds
  expect_refusal(d, ends_of(d.boundary, q, bad), DpOptions{}, "end: the fixed configuration at t = 1");
  DpOptions dp;
  dp.spacing = 0.0;
  expect_refusal(c.deform, ends_of(c.deform.boundary, q, q), dp, "dp.spacing");
  auto y = YAML::LoadFile(std::string(BBPLAN_SOURCE_DIR) + "/experiments/ch4_crank_gamma2.yaml");
  y["task"]["motion"]["center"][0] = 0.62;  // the circle leaves the dexterous W-sheet (|p| up to 0.82 > 0.78)
  const auto out = io::parse_config(y, "crank beyond the sheet");
  try {
    (void)rikc_dynamic_programming(*out.chain, *out.task, out.deform, ends_of(out.deform.boundary), DpOptions{});
    ADD_FAILURE() << "a task outside the dexterous W-sheet accepted";
  } catch (const InvalidInput& x) {
    EXPECT_NE(std::string(x.what()).find("t = "), std::string::npos) << x.what();
  }
  y = YAML::LoadFile(std::string(BBPLAN_SOURCE_DIR) + "/experiments/ch4_crank_gamma2.yaml");
  y["deform"]["boundary"] = "periodic";
  y["task"]["motion"] = YAML::Load("{type: linear, start: [0.4, 0], end: [0.6, 0]}");
  try {
    const auto line = io::parse_config(y, "a line with periodic ends");
    (void)rikc_dynamic_programming(*line.chain, *line.task, line.deform, ends_of(line.deform.boundary), DpOptions{});
    ADD_FAILURE() << "periodic ends on an open task accepted";
  } catch (const InvalidInput& x) {
    EXPECT_NE(std::string(x.what()).find("periodic"), std::string::npos) << x.what();
  }
}

}  // namespace
}  // namespace bb::global
