// The boundary-edge planner's classifier (Sec. 4.4.1) on cases small enough to verify by hand: the
// Ch. 3 arm's tip moves straight out from r = 0.55 to r = 0.95. On the self-motion at distance r the
// largest elbow angle |q2| is reached with the wrist pointing at the base, |w| = r - l3:
//   max |q2|(r) = acos(((r - l3)^2 - l1^2 - l2^2) / (2 l1 l2)),
// which falls as r grows. With the limit a = max |q2|(0.75) the limit stops touching the self-motion
// at t = 0.5 (r = 0.75):
//  - with |q2| <= a the truncated self-motion becomes whole: a joint-limit bifurcation at t = 0.5;
//  - with q2 >= a the feasible part shrinks to nothing: premature termination at a tangency, t = 0.5;
//  - adding a limit on q1 at the value the edge q2 = a passes at t = 0.25: two saturated at t = 0.25.
#include <gtest/gtest.h>

#include "feasible/boundary_edge_planner.hpp"
#include "rikc/thesis_models.hpp"
#include "selfmotion/self_motion_tracer.hpp"

namespace bb::feasible {
namespace {

constexpr double l1 = 0.4, l2 = 1.0 / 3.0, l3 = 4.0 / 15.0;

double max_elbow(double r) { return std::acos(((r - l3) * (r - l3) - l1 * l1 - l2 * l2) / (2 * l1 * l2)); }

rikc::TaskManipulationPath radial_task() {
  TwistVector a(2), b(2);
  a << 0.55, 0.0;
  b << 0.95, 0.0;
  return rikc::TaskManipulationPath(rikc::TaskSpace{rikc::TaskKind::kParticlePlanar, false},
                                    std::make_shared<rikc::LinearMotion>(a, b), nullptr);
}

rikc::PlanarChain arm_with_limits(std::vector<std::optional<rikc::JointInterval>> limits) {
  auto p = rikc::chapter3_arm().parameters();
  p.joint_limits = std::move(limits);
  return rikc::PlanarChain(p);
}

// A feasible configuration at t = 0 on the limit of q2 (upper or lower), from the self-motion.
JointVector start_on_limit(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task, bool upper) {
  TaskVector x0;
  task.evaluate(0.0, x0);
  // a feasible start: scan the tip orientation phi and both elbows
  JointVector q(3);
  bool feasible = false;
  for (int k = 0; k < 720 && !feasible; ++k)
    for (const int elbow : {1, -1}) {
      if (feasible) break;
      const double phi = -M_PI + 2 * M_PI * k / 720;
      const double wx = 0.55 - l3 * std::cos(phi), wy = -l3 * std::sin(phi);
      const double c2 = (wx * wx + wy * wy - l1 * l1 - l2 * l2) / (2 * l1 * l2);
      if (std::abs(c2) > 1.0) continue;
      q[1] = elbow * std::acos(c2);
      q[0] = std::atan2(wy, wx) - std::atan2(l2 * std::sin(q[1]), l1 + l2 * std::cos(q[1]));
      q[2] = phi - q[0] - q[1];
      feasible = q[1] > chain.lower_limit(1) + 0.05 && q[1] < chain.upper_limit(1) - 0.05;
    }
  if (!feasible) ADD_FAILURE() << "no feasible start";
  selfmotion::SelfMotionTracer tracer(chain, task.space());
  const selfmotion::SelfMotionPath path = tracer.trace(x0, q);
  for (const auto* stop : {&path.lower_stop(), &path.upper_stop()})
    if (stop->reason == selfmotion::StopReason::kLimit && stop->coordinate == 1 && stop->upper == upper)
      return path.configuration(stop == &path.lower_stop() ? path.lower_bound() : path.upper_bound());
  ADD_FAILURE() << "no self-motion stop on the " << (upper ? "upper" : "lower") << " limit of q2";
  return q;
}

// The fold at the tangency is met to the planner's step resolution; 1e-4 in t is well above it.
constexpr double kTangencyTolerance = 1e-4;

TEST(BoundaryEdge, ReleasingAtATangencyThatRejoinsTheSelfMotionIsAJointLimitBifurcation) {
  const double a = max_elbow(0.75);
  const auto chain = arm_with_limits({std::nullopt, rikc::JointInterval{-a, a}, std::nullopt});
  const auto task = radial_task();
  const JointVector q0 = start_on_limit(chain, task, true);
  const auto r = plan_boundary_edge(chain, task, 0.0, q0, 1, true, true);
  EXPECT_EQ(r.end, BoundaryEdgeEnd::kJointLimitBifurcation) << r.message;
  EXPECT_NEAR(r.t_end, 0.5, kTangencyTolerance);
  for (const auto& s : r.edge.samples) EXPECT_EQ(s.q[1], a);
}

TEST(BoundaryEdge, AFeasibleRegionThatVanishesAtATangencyIsPrematureTermination) {
  const double a = max_elbow(0.75);
  const auto chain = arm_with_limits({std::nullopt, rikc::JointInterval{a, M_PI}, std::nullopt});
  const auto task = radial_task();
  const JointVector q0 = start_on_limit(chain, task, false);
  const auto r = plan_boundary_edge(chain, task, 0.0, q0, 1, false, true);
  EXPECT_EQ(r.end, BoundaryEdgeEnd::kPrematureTangency) << r.message;
  EXPECT_NEAR(r.t_end, 0.5, kTangencyTolerance);
}

TEST(BoundaryEdge, TwoEdgesMeetingIsPrematureTerminationWithTwoSaturated) {
  const double a = max_elbow(0.75);
  const auto task = radial_task();
  // the q1 the edge q2 = a passes at t = 0.25
  const auto free_chain = arm_with_limits({std::nullopt, rikc::JointInterval{-a, a}, std::nullopt});
  const JointVector q0 = start_on_limit(free_chain, task, true);
  const auto reference = plan_boundary_edge(free_chain, task, 0.0, q0, 1, true, true);
  double q1_quarter = 0.0;
  for (size_t i = 1; i < reference.edge.samples.size(); ++i) {
    const auto &s0 = reference.edge.samples[i - 1], &s1 = reference.edge.samples[i];
    if (s0.t <= 0.25 && s1.t >= 0.25) q1_quarter = s0.q[0] + (s1.q[0] - s0.q[0]) * (0.25 - s0.t) / (s1.t - s0.t);
  }
  const bool q1_rises = reference.edge.samples[10].q[0] > q0[0];
  const rikc::JointInterval q1_limit = q1_rises ? rikc::JointInterval{-10.0, q1_quarter} : rikc::JointInterval{q1_quarter, 10.0};
  const auto chain = arm_with_limits({q1_limit, rikc::JointInterval{-a, a}, std::nullopt});
  const auto r = plan_boundary_edge(chain, task, 0.0, q0, 1, true, true);
  EXPECT_EQ(r.end, BoundaryEdgeEnd::kPrematureTwoSaturated) << r.message;
  EXPECT_EQ(r.second_coordinate, 0);
  // the crossing is located to the event tolerance; the interpolated reference q1 to ~h^2 q1''
  EXPECT_NEAR(r.t_end, 0.25, 1e-4);
}

TEST(BoundaryEdge, AnEdgeWithoutObstacleReachesTheTaskEnd) {
  const double a = max_elbow(0.75);
  const auto chain = arm_with_limits({std::nullopt, rikc::JointInterval{-a, a}, std::nullopt});
  const auto task = radial_task();
  // backward from a configuration on the limit at t = 0.25: the edge exists back to t = 0
  const JointVector q0 = start_on_limit(chain, task, true);
  const auto forward = plan_boundary_edge(chain, task, 0.0, q0, 1, true, true);
  const instant::PathSample* quarter = nullptr;
  for (const auto& s : forward.edge.samples)
    if (s.t <= 0.25) quarter = &s;
  ASSERT_NE(quarter, nullptr);
  const auto back = plan_boundary_edge(chain, task, quarter->t, quarter->q, 1, true, false);
  EXPECT_EQ(back.end, BoundaryEdgeEnd::kTaskEnd) << back.message;
  EXPECT_DOUBLE_EQ(back.t_end, 0.0);
  EXPECT_LT((back.edge.samples.back().q - q0).norm(), 1e-6);
}

}  // namespace
}  // namespace bb::feasible
