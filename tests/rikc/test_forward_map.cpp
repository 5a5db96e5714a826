// f(q) and the total Jacobian J_x_q (2.12)-(2.21) against central finite differences on 3R, 5R and
// 7R chains (rigid, VSA, VSA with gravity) in both task spaces, at random, special (stretched,
// folded) and near-singular configurations; C_x symmetric positive definite; the thesis's printed
// start configurations map onto their task start points.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <numbers>

#include "common/robots.hpp"
#include "rikc/forward_map.hpp"

namespace bb::rikc {
namespace {

using testing::finite_difference;

// Central differences with h = 1e-6 have truncation error ~ h^2 |f'''| ~ 1e-12 and rounding error
// ~ eps |f| / h ~ 1e-10 for |f| <= 10 (compliances up to 5 times |t|^2 <= 1): 1e-7 absolute is
// three orders above both.
constexpr double kStep = 1e-6;
constexpr double kTolerance = 1e-7;

Eigen::VectorXd f_of(const PlanarChain& chain, const TaskSpace& space, const Eigen::VectorXd& q) {
  TaskVector x;
  forward_map(chain, space, q, x);
  return x;
}

class ForwardMapTest : public ::testing::TestWithParam<int> {};

TEST_P(ForwardMapTest, JacobianMatchesFiniteDifferences) {
  const auto cases = testing::robot_cases();
  const auto& rc = cases[static_cast<size_t>(GetParam())];
  std::mt19937 rng(42 + GetParam());
  std::vector<JointVector> configurations;
  for (int k = 0; k < 20; ++k) configurations.push_back(testing::random_configuration(rc.chain, rng));
  // special: stretched (q_p = 0) and folded (q_p2 = pi) chains; near-singular: almost stretched
  JointVector special = configurations[0];
  special.head(rc.chain.kinematic_joints()).setZero();
  configurations.push_back(special);
  special[1] = std::numbers::pi;
  configurations.push_back(special);
  special.head(rc.chain.kinematic_joints()).setConstant(1e-5);
  configurations.push_back(special);

  for (const auto& q : configurations) {
    TaskVector x;
    TaskJacobian J;
    forward_map(rc.chain, rc.space, q, x, &J);
    const Eigen::VectorXd qd = q;
    const Eigen::MatrixXd Jfd =
        finite_difference([&](const Eigen::VectorXd& v) { return f_of(rc.chain, rc.space, v); }, qd, kStep);
    ASSERT_EQ(J.rows(), rc.space.dim());
    ASSERT_EQ(J.cols(), rc.chain.joint_coordinates());
    EXPECT_LT((J - Jfd).cwiseAbs().maxCoeff(), kTolerance) << rc.name << " at q = " << q.transpose();
    // J_pc = 0 (2.13)
    if (rc.space.compliance) {
      EXPECT_EQ(J.topRightCorner(rc.space.kinematic_dim(), rc.chain.kinematic_joints()).cwiseAbs().maxCoeff(), 0.0);
    }
  }
}

class TaskComplianceTest : public ::testing::TestWithParam<int> {};

TEST_P(TaskComplianceTest, IsSymmetricPositiveDefiniteAndMatchesJppCqJppT) {
  const auto cases = testing::robot_cases();
  const auto& rc = cases[static_cast<size_t>(GetParam())];
  std::mt19937 rng(7 + GetParam());
  const int np = rc.chain.kinematic_joints(), mp = rc.space.kinematic_dim();
  for (int k = 0; k < 20; ++k) {
    const JointVector q = testing::random_configuration(rc.chain, rng);
    const ComplianceMatrix c = task_compliance(rc.chain, rc.space, q);
    EXPECT_LT((c - c.transpose()).cwiseAbs().maxCoeff(), 1e-15);
    const Eigen::SelfAdjointEigenSolver<ComplianceMatrix> eig(c);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << rc.name;
    TaskVector x;
    TaskJacobian J;
    forward_map(rc.chain, rc.space, q, x, &J);
    const Eigen::MatrixXd jpp = J.topLeftCorner(mp, np);
    const Eigen::MatrixXd cq = q.segment(np, np).asDiagonal();
    const Eigen::MatrixXd c215 = jpp * cq * jpp.transpose();  // (2.15)
    EXPECT_LT((c215 - Eigen::MatrixXd(c)).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((unsort_upper(x.segment(mp, rc.space.compliance_dim()), mp) - c).cwiseAbs().maxCoeff(), 1e-15);
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, ForwardMapTest, ::testing::Range(0, static_cast<int>(testing::robot_cases().size())),
                         [](const auto& param_info) { return testing::robot_case_name(param_info.param); });
INSTANTIATE_TEST_SUITE_P(CompliantRobots, TaskComplianceTest,
                         ::testing::ValuesIn(testing::robot_case_indices([](const auto& c) { return c.space.compliance; })),
                         [](const auto& param_info) { return testing::robot_case_name(param_info.param); });

TEST(ForwardMap, JacobianOfThreeRIsEquation2_43) {
  const PlanarChain chain = three_r_vsa(false);
  const TaskSpace space{TaskKind::kParticlePlanar, true};
  JointVector q(6);
  q << 0.3, -0.7, 1.1, 0.2, 0.3, 0.4;
  const ChainGeometry g = chain_geometry(chain, q);
  TaskVector x;
  TaskJacobian J;
  forward_map(chain, space, q, x, &J);
  const Eigen::Matrix2d omega{{0, -1}, {1, 0}};
  Eigen::Matrix<double, 2, 3> r;
  r << g.p.col(0) + g.p.col(1) + g.p.col(2), g.p.col(1) + g.p.col(2), g.p.col(2);
  EXPECT_LT((J.topLeftCorner(2, 3) - omega * r).cwiseAbs().maxCoeff(), 1e-15);
}

// First-order effect of printing each coordinate to its digits: |dx_i| <= sum_k |J_ik| delta_k with
// delta_k half a unit of the last printed digit of coordinate k.
TaskVector rounding_bound(const PlanarChain& chain, const TaskSpace& space, const JointVector& q,
                          const std::vector<double>& delta) {
  TaskVector x;
  TaskJacobian J;
  forward_map(chain, space, q, x, &J);
  Eigen::VectorXd d(q.size());
  for (Eigen::Index k = 0; k < q.size(); ++k) d[k] = delta[static_cast<size_t>(k)];
  return J.cwiseAbs() * d;
}

// docs/errata.md §0: the thesis's q0a and q0b map onto the block-sliding start (0.3, 0.15),
// diag(0.01, 0.1) within the rounding of their printed digits (first order, plus 10% for the
// second-order terms).
TEST(ForwardMap, PrintedThreeRStartsMapOntoTheBlockSlidingTaskWithinTheirRounding) {
  const double d = std::numbers::pi / 180;
  const PlanarChain chain = three_r_vsa(true);
  const auto task = block_sliding_task();
  TaskVector x0;
  task.evaluate(0.0, x0);
  struct Printed {
    std::vector<double> q, delta;
  };
  const std::vector<Printed> starts = {
      {{106 * d, -149 * d, 42.9 * d, 0.187, 0.0676, 5.86}, {0.5 * d, 0.5 * d, 0.05 * d, 5e-4, 5e-5, 5e-3}},
      {{77.3 * d, -121 * d, -136 * d, 0.111, 0.0840, 7.16}, {0.05 * d, 0.5 * d, 0.5 * d, 5e-4, 5e-5, 5e-3}}};
  for (const auto& p : starts) {
    JointVector q(6);
    for (int i = 0; i < 6; ++i) q[i] = p.q[static_cast<size_t>(i)];
    TaskVector x;
    forward_map(chain, task.space(), q, x);
    const TaskVector bound = 1.1 * rounding_bound(chain, task.space(), q, p.delta);
    for (int i = 0; i < 5; ++i) EXPECT_LE(std::abs(x[i] - x0[i]), bound[i]) << task.space().coordinate_name(i);
  }
}

// docs/errata.md §10: the printed 5R start misses its (corrected) task by more than its rounding: the
// tip orientation sums to 88.6 deg against 90 deg, twice the rounding bound.
TEST(ForwardMap, PrintedFiveRStartMissesTheTaskByMoreThanItsRounding) {
  const double d = std::numbers::pi / 180;
  const PlanarChain chain = five_r_vsa();
  const auto task = five_r_task(TaskKind::kGeneralPlanar);
  JointVector q(10);
  q << 62.7 * d, -137 * d, -46.0 * d, -68.4 * d, -82.7 * d, 4.85, 0.654, 0.337, 3.76, 0.396;
  TaskVector x, x0, e;
  forward_map(chain, task.space(), q, x);
  task.evaluate(0.0, x0);
  task_difference(task.space(), x, x0, e);
  EXPECT_NEAR(wrap_angle(x[2]) / d, 88.6, 0.05);
  const TaskVector bound = rounding_bound(chain, task.space(), q,
                                          {0.05 * d, 0.5 * d, 0.05 * d, 0.05 * d, 0.05 * d, 5e-3, 5e-4, 5e-4, 5e-3, 5e-4});
  EXPECT_GT(std::abs(e[2]), 1.5 * bound[2]);
}

TEST(ForwardMap, RejectsMismatchedInput) {
  const PlanarChain chain = three_r_vsa(false);
  TaskVector x;
  JointVector q(5);
  q.setOnes();
  EXPECT_THROW(forward_map(chain, TaskSpace{TaskKind::kParticlePlanar, true}, q, x), InvalidInput);
  q.resize(6);
  q.setOnes();
  EXPECT_THROW(forward_map(chain, TaskSpace{TaskKind::kParticlePlanar, false}, q, x), InvalidInput);
  EXPECT_THROW(forward_map(chain, TaskSpace{TaskKind::kGeneralPlanar, true}, q, x), InvalidInput);  // n = m
}

TEST(TaskSpace, OrientationDifferenceIsTakenModuloTwoPi) {
  const TaskSpace space{TaskKind::kGeneralPlanar, false};
  TaskVector a(3), b(3), e;
  a << 0, 0, std::numbers::pi / 2;
  b << 0, 0, std::numbers::pi / 2 - 4 * std::numbers::pi + 1e-3;
  task_difference(space, a, b, e);
  EXPECT_NEAR(e[2], -1e-3, 1e-12);
  EXPECT_DOUBLE_EQ(wrap_angle(std::numbers::pi), std::numbers::pi);
  EXPECT_DOUBLE_EQ(wrap_angle(-std::numbers::pi), std::numbers::pi);
}

}  // namespace
}  // namespace bb::rikc
