// h(q), J_phi_q (2.30), the gravity torque (2.45, corrected) and W (2.33) against finite
// differences and hand-derived forms.
#include <gtest/gtest.h>

#include "common/robots.hpp"
#include "rikc/actuator_map.hpp"
#include "rikc/forward_map.hpp"

namespace bb::rikc {
namespace {

using testing::finite_difference;

// Same step and tolerance reasoning as in test_forward_map.cpp; h_c has |d^3/dq^3| = 2 / (xi q^3),
// up to 3.4e5 at q_c = 0.01, so with h = 1e-6 scaled by max(1, |q|) the truncation error is below
// 1e-7 everywhere in the sampled range.
constexpr double kStep = 1e-6;
constexpr double kTolerance = 1e-7;

class ActuatorMapTest : public ::testing::TestWithParam<int> {};

TEST_P(ActuatorMapTest, ActuatorJacobianMatchesFiniteDifferences) {
  const auto cases = testing::robot_cases();
  const auto& rc = cases[static_cast<size_t>(GetParam())];
  std::mt19937 rng(1234 + GetParam());
  for (int k = 0; k < 20; ++k) {
    JointVector q = testing::random_configuration(rc.chain, rng);
    if (k == 0) q.head(rc.chain.kinematic_joints()).setZero();  // stretched: the largest moment arms
    JointMatrix J_phi;
    actuator_jacobian(rc.chain, q, J_phi);
    const Eigen::MatrixXd fd = finite_difference(
        [&](const Eigen::VectorXd& v) {
          JointVector phi;
          actuator_map(rc.chain, v, phi);
          return Eigen::VectorXd(phi);
        },
        Eigen::VectorXd(q), kStep);
    EXPECT_LT((J_phi - fd).cwiseAbs().maxCoeff(), kTolerance) << rc.name;
    if (rc.chain.has_vsa()) {  // J_phi,cp = 0 (2.30)
      const int np = rc.chain.kinematic_joints();
      EXPECT_EQ(J_phi.bottomLeftCorner(np, np).cwiseAbs().maxCoeff(), 0.0);
    }
    JointMatrix W;
    weighting_matrix(rc.chain, Criterion::kActuatorVelocity, q, W);
    EXPECT_LT((W - J_phi.transpose() * J_phi).cwiseAbs().maxCoeff(), 1e-14);
    weighting_matrix(rc.chain, Criterion::kJointVelocity, q, W);
    EXPECT_TRUE(W.isIdentity());
  }
}

class GravityTorqueTest : public ::testing::TestWithParam<int> {};

TEST_P(GravityTorqueTest, JacobianMatchesFiniteDifferences) {
  const auto cases = testing::robot_cases();
  const auto& rc = cases[static_cast<size_t>(GetParam())];
  std::mt19937 rng(99 + GetParam());
  for (int k = 0; k < 20; ++k) {
    const JointVector q = testing::random_configuration(rc.chain, rng);
    KinematicVector g;
    KinematicMatrix dg;
    gravity_torque(rc.chain, q, g, &dg);
    const Eigen::MatrixXd fd = finite_difference(
        [&](const Eigen::VectorXd& v) {
          KinematicVector gv;
          gravity_torque(rc.chain, v, gv);
          return Eigen::VectorXd(gv);
        },
        Eigen::VectorXd(q), kStep);
    EXPECT_LT((dg - fd.leftCols(rc.chain.kinematic_joints())).cwiseAbs().maxCoeff(), kTolerance);
    EXPECT_LT((dg - dg.transpose()).cwiseAbs().maxCoeff(), 1e-15);  // a Hessian of V
    // g = dV/dq, V = sum_j w_j y_cm,j: compare with the finite-difference gradient of V
    const Eigen::MatrixXd dv = finite_difference(
        [&](const Eigen::VectorXd& v) {
          const ChainGeometry geo = chain_geometry(rc.chain, v);
          double V = 0.0, y = 0.0;
          for (int j = 0; j < rc.chain.kinematic_joints(); ++j) {
            V += rc.chain.gravity_weight(j) * (y + 0.5 * geo.p(1, j));
            y += geo.p(1, j);
          }
          return Eigen::VectorXd::Constant(1, V);
        },
        Eigen::VectorXd(q), kStep);
    EXPECT_LT((g.transpose() - dv.leftCols(rc.chain.kinematic_joints())).cwiseAbs().maxCoeff(), kTolerance);
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, ActuatorMapTest, ::testing::Range(0, static_cast<int>(testing::robot_cases().size())),
                         [](const auto& param_info) { return testing::robot_case_name(param_info.param); });
INSTANTIATE_TEST_SUITE_P(GravityRobots, GravityTorqueTest,
                         ::testing::ValuesIn(testing::robot_case_indices([](const auto& c) { return c.chain.has_gravity(); })),
                         [](const auto& param_info) { return testing::robot_case_name(param_info.param); });

// (2.45) with its typo corrected (docs/errata.md §2): joint 1's second moment arm is p_x1 + p_x2 / 2.
TEST(ActuatorMap, ThreeRGravityTorqueIsCorrectedEquation2_45) {
  const PlanarChain chain = three_r_vsa(true);
  JointVector q(6);
  q << 0.4, -0.9, 0.5, 0.1, 0.1, 0.1;
  const ChainGeometry g = chain_geometry(chain, q);
  const double px1 = g.p(0, 0), px2 = g.p(0, 1), px3 = g.p(0, 2);
  Eigen::Matrix3d m;
  m << px1 / 2, px1 + px2 / 2, px1 + px2 + px3 / 2, 0, px2 / 2, px2 + px3 / 2, 0, 0, px3 / 2;
  const Eigen::Vector3d expected = m * Eigen::Vector3d(0.46, 0.43, 0.11);
  KinematicVector torque;
  gravity_torque(chain, q, torque);
  EXPECT_LT((torque - expected).cwiseAbs().maxCoeff(), 1e-15);
  JointVector phi;
  actuator_map(chain, q, phi);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(phi[i], q[i] + q[3 + i] * expected[i], 1e-15);  // (2.24)
}

TEST(ActuatorMap, VsaProfileMapsItsLimitsAndInverts) {
  const VsaProfile vsa;
  EXPECT_DOUBLE_EQ(vsa.actuator(vsa.compliance_min), 0.0);
  // xi = 5.86 is printed to 3 digits: ln(1e4) / (pi / 2) = 5.8635, so phi_c(10) is pi/2 within 2e-3.
  EXPECT_NEAR(vsa.actuator(vsa.compliance_max), 1.5708, 2e-3);
  for (double qc : {0.001, 0.05, 1.0, 10.0}) EXPECT_NEAR(vsa.compliance(vsa.actuator(qc)), qc, 1e-14 * qc);
  // without gravity W = diag(1, ..., (xi qc)^-2) (4.20)
  const PlanarChain chain = three_r_vsa(false);
  JointVector q(6);
  q << 0.1, 0.2, 0.3, 0.5, 0.05, 2.0;
  JointMatrix W;
  weighting_matrix(chain, Criterion::kActuatorVelocity, q, W);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(W(i, i), 1.0);
    EXPECT_NEAR(W(3 + i, 3 + i), 1.0 / std::pow(5.86 * q[3 + i], 2), 1e-12);
  }
  EXPECT_TRUE(W.isDiagonal());
}

TEST(ActuatorMap, RigidArmWeightIsTransmissionRatiosSquared) {
  const PlanarChain chain = chapter3_arm();
  JointVector q(3);
  q << 0.3, 0.2, 0.1;
  JointMatrix W;
  weighting_matrix(chain, Criterion::kActuatorVelocity, q, W);
  EXPECT_NEAR(W(0, 0), 1.0, 1e-15);  // rho_1 = l1 + l2 + l3 = 1   (3.15)
  EXPECT_NEAR(W(1, 1), 0.36, 1e-15);  // rho_2 = l2 + l3 = 0.6
  EXPECT_NEAR(W(2, 2), std::pow(4.0 / 15.0, 2), 1e-15);
}

TEST(ActuatorMap, RejectsNonPositiveCompliance) {
  const PlanarChain chain = three_r_vsa(false);
  JointVector q(6), phi;
  q << 0.1, 0.2, 0.3, 0.5, 0.0, 2.0;
  EXPECT_THROW(actuator_map(chain, q, phi), InvalidInput);
}

}  // namespace
}  // namespace bb::rikc

namespace bb::rikc {
namespace {

// d(v^T W(q) v)/dq against central differences of W, on every robot and both criteria.
class WeightingGradientTest : public ::testing::TestWithParam<int> {};

TEST_P(WeightingGradientTest, MatchesFiniteDifferences) {
  const auto cases = testing::robot_cases();
  const auto& rc = cases[static_cast<size_t>(GetParam())];
  std::mt19937 rng(555 + GetParam());
  std::normal_distribution<double> normal;
  for (int k = 0; k < 10; ++k) {
    const JointVector q = testing::random_configuration(rc.chain, rng);
    JointVector v(q.size());
    for (int i = 0; i < v.size(); ++i) v[i] = normal(rng);
    for (auto criterion : {Criterion::kActuatorVelocity, Criterion::kJointVelocity}) {
      JointVector g;
      weighting_gradient(rc.chain, criterion, q, v, g);
      const Eigen::MatrixXd fd = finite_difference(
          [&](const Eigen::VectorXd& x) {
            JointMatrix W;
            weighting_matrix(rc.chain, criterion, x, W);
            return Eigen::VectorXd::Constant(1, v.dot(W * v));
          },
          Eigen::VectorXd(q), kStep);
      // v^T W v reaches |v|^2 / (xi qc)^2 ~ 1e4 at qc = 0.01: the tolerance scales with it
      const double scale = std::max(1.0, fd.cwiseAbs().maxCoeff());
      EXPECT_LT((g.transpose() - fd).cwiseAbs().maxCoeff(), 1e-6 * scale) << rc.name;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, WeightingGradientTest, ::testing::Range(0, static_cast<int>(testing::robot_cases().size())),
                         [](const auto& param_info) { return testing::robot_case_name(param_info.param); });

}  // namespace
}  // namespace bb::rikc
