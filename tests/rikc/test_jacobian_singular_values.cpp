// sigma_min / sigma_max of task Jacobians (jacobian_singular_values.hpp) against Eigen's SVD: the
// closed form for two rows on random Jacobians of every arm, on near-singular ones (a rank-one
// matrix perturbed by 1e-6 to 1e-12, where the relative error of a difference of eigenvalues would
// show), and at exact singularities; the SVD path for more rows. And rikc::constant_weight, which
// lets the tracer factor W once: W(q) must then be the same at every q.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <limits>
#include <random>

#include "common/robots.hpp"
#include "rikc/actuator_map.hpp"
#include "rikc/forward_map.hpp"
#include "rikc/jacobian_singular_values.hpp"

namespace bb::rikc {
namespace {

double by_svd(const TaskJacobian& J) {
  const Eigen::JacobiSVD<TaskJacobian> svd(J);
  const auto& s = svd.singularValues();
  return s[0] > 0.0 ? s[s.size() - 1] / s[0] : 0.0;
}

JointVector random_configuration(const PlanarChain& chain, std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-3.0, 3.0), compliance(0.2, 1.0);
  JointVector q(chain.joint_coordinates());
  for (int i = 0; i < chain.joint_coordinates(); ++i) q[i] = i < chain.kinematic_joints() ? angle(rng) : compliance(rng);
  return q;
}

TEST(JacobianSingularValues, MatchesTheSvdOnEveryArmsJacobians) {
  std::mt19937 rng(20261218);
  int two_rows = 0;
  for (const auto& rc : testing::robot_cases())
    for (int trial = 0; trial < 50; ++trial) {
      const JointVector q = random_configuration(rc.chain, rng);
      TaskVector x;
      TaskJacobian J;
      forward_map(rc.chain, rc.space, q, x, &J);
      two_rows += J.rows() == 2 ? 1 : 0;
      const double expected = by_svd(J);
      // both are backward stable: their difference is rounding relative to sigma_max, so 1e-13
      // absolute on a ratio in [0, 1] (measured: below 1e-15)
      EXPECT_NEAR(relative_smallest_singular_value(J), expected, 1e-13) << rc.name << " trial " << trial;
    }
  EXPECT_GT(two_rows, 100);  // the closed form was exercised
}

TEST(JacobianSingularValues, IsAccurateNearAndAtASingularity) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (int n : {2, 3, 5, 7})
    for (double eps : {1e-6, 1e-9, 1e-12}) {
      TaskJacobian J(2, n);
      Eigen::VectorXd u(2), v(n), w(n);
      for (int i = 0; i < 2; ++i) u[i] = g(rng);
      for (int i = 0; i < n; ++i) v[i] = g(rng), w[i] = g(rng);
      J = u * v.transpose();
      J.row(1) += eps * w.transpose();  // rank one, perturbed: sigma_min ~ eps
      const double expected = by_svd(J), got = relative_smallest_singular_value(J);
      // relative accuracy of the small ratio itself: the minors carry no cancellation beyond
      // that of their two products (~1e-16 relative to |J|^2), i.e. 1e-16 / ratio relative
      EXPECT_NEAR(got / expected, 1.0, 1e-15 / expected + 1e-9) << n << " " << eps;
      J.row(1) = 2.0 * J.row(0);  // exactly singular: every minor is exactly 0
      EXPECT_EQ(relative_smallest_singular_value(J), 0.0) << n;
    }
  TaskJacobian zero = TaskJacobian::Zero(2, 3);
  EXPECT_EQ(relative_smallest_singular_value(zero), 0.0);
  TaskJacobian nan = TaskJacobian::Ones(2, 3);
  nan(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(relative_smallest_singular_value(nan), 0.0);
  // any scale: the fourth powers of entries of 1e-100 or 1e100 would underflow or overflow unscaled
  TaskJacobian unit(2, 3);
  unit << 0.3, -1.2, 0.7, 0.9, 0.4, -0.5;
  for (double scale : {1e-150, 1e-100, 1e100, 1e150}) {
    const TaskJacobian scaled = scale * unit;
    EXPECT_NEAR(relative_smallest_singular_value(scaled), by_svd(unit), 1e-14) << scale;
  }
  TaskJacobian three(3, 4);
  three << 1, 2, 3, 4, 0, 1, 0, 1, 2, 0, 1, 0;
  EXPECT_NEAR(relative_smallest_singular_value(three), by_svd(three), 1e-15);
}

TEST(ConstantWeight, MeansTheSameWAtEveryConfiguration) {
  std::mt19937 rng(3);
  int constant = 0, varying = 0;
  for (const auto& rc : testing::robot_cases())
    for (const auto criterion : {Criterion::kActuatorVelocity, Criterion::kJointVelocity}) {
      JointMatrix W0, W;
      JointVector q0 = random_configuration(rc.chain, rng);
      weighting_matrix(rc.chain, criterion, q0, W0);
      bool same = true;
      for (int trial = 0; trial < 20; ++trial) {
        weighting_matrix(rc.chain, criterion, random_configuration(rc.chain, rng), W);
        same = same && W == W0;  // bit for bit: the tracer's cached factor must be the one it would compute
      }
      EXPECT_EQ(constant_weight(rc.chain, criterion), same) << rc.name;
      (same ? constant : varying) += 1;
    }
  EXPECT_GT(constant, 0);
  EXPECT_GT(varying, 0);
}

}  // namespace
}  // namespace bb::rikc
