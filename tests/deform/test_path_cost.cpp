// The deformation's joint-path spline and the exact gradient of the path cost (3.2).
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "common/robots.hpp"
#include "deform/path_cost.hpp"

namespace bb::deform {
namespace {

std::vector<double> uneven_knots(int k, double jitter, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  std::vector<double> t(static_cast<size_t>(k));
  for (int i = 0; i < k; ++i) t[static_cast<size_t>(i)] = (i + (i > 0 && i < k - 1 ? u(rng) : 0.0)) / (k - 1);
  return t;
}

double value(const JointPathSpline& s, const Eigen::VectorXd& y, double t, double shift = 0.0, double* d = nullptr) {
  Eigen::VectorXd b, db;
  double c, dc;
  s.basis(t, b, db, &c, &dc);
  if (d) *d = db.dot(y) + dc * shift;
  return b.dot(y) + c * shift;
}

TEST(JointPathSpline, NotAKnotReproducesACubicOnUnevenKnots) {
  const JointPathSpline s(uneven_knots(7, 0.3, 1));
  auto f = [](double t) { return 0.3 - t + 2 * t * t - 1.5 * t * t * t; };
  Eigen::VectorXd y(7);
  for (int i = 0; i < 7; ++i) y[i] = f(s.times()[static_cast<size_t>(i)]);
  for (double t : {0.0, 0.11, 0.5, 0.77, 1.0}) {
    double d;
    EXPECT_NEAR(value(s, y, t, 0.0, &d), f(t), 1e-13);
    EXPECT_NEAR(d, -1 + 4 * t - 4.5 * t * t, 1e-12);
  }
}

TEST(JointPathSpline, PeriodicSplineJoinsItsEndsWithEqualSlopeAndTheShift) {
  const JointPathSpline s(uneven_knots(12, 0.2, 2), SplineEnds::kPeriodic);
  const double shift = 2 * std::numbers::pi;
  Eigen::VectorXd y(11);
  auto f = [&](double t) { return std::sin(2 * std::numbers::pi * t) + shift * t; };
  for (int i = 0; i < 11; ++i) y[i] = f(s.times()[static_cast<size_t>(i)]);
  double d0, d1;
  const double v0 = value(s, y, 0.0, shift, &d0), v1 = value(s, y, 1.0, shift, &d1);
  EXPECT_NEAR(v1 - v0, shift, 1e-13);
  EXPECT_NEAR(d1, d0, 1e-12);
  // interpolates its nodes, and the periodic function to the spline's O(h^4) error (h ~ 0.1)
  for (int i = 0; i < 11; ++i) EXPECT_NEAR(value(s, y, s.times()[static_cast<size_t>(i)], shift), y[i], 1e-13);
  for (double t : {0.05, 0.33, 0.61, 0.97}) EXPECT_NEAR(value(s, y, t, shift), f(t), 2e-3);
}

TEST(PathCost, IsExactForAStraightPathWithConstantWeight) {
  const rikc::PlanarChain chain = rikc::chapter3_arm();
  const JointPathSpline s(uneven_knots(5, 0.3, 3));
  const PathCost cost(chain, rikc::Criterion::kActuatorVelocity, s);
  Eigen::MatrixXd Y(5, 3);
  const Eigen::Vector3d a(0.1, -0.2, 0.3), b(1.0, 2.0, -1.0);
  for (int i = 0; i < 5; ++i) Y.row(i) = (a + s.times()[static_cast<size_t>(i)] * b).transpose();
  const double expected = 0.5 * (b[0] * b[0] * 1.0 + b[1] * b[1] * 0.36 + b[2] * b[2] * std::pow(4.0 / 15, 2));
  EXPECT_NEAR(cost.evaluate(Y, Eigen::VectorXd()), expected, 1e-14);
}

// dG/dY against central differences on random node sets: rigid, VSA and VSA with gravity, all
// three end conditions. The cost is smooth in Y; h = 1e-6 gives truncation ~1e-12 and rounding
// ~1e-16 G / 1e-6: the bound 1e-6 relative to the gradient's size is generous and still sharp
// against a wrong term (those show up at 1e-2 and above).
// The spline in the joint coordinates, and (VSA arms) with the compliances' spline in log q_c
// (spline_coordinates.hpp): Y is then in spline coordinates, and the gradient too. The gravity arms'
// W is not separable, so the general chain rule (gradient_to_spline) is checked there.
TEST(PathCost, GradientMatchesFiniteDifferences) {
  std::mt19937 rng(11);
  const auto cases = testing::robot_cases();
  for (const auto& rc : cases)
    for (auto compliance : {ComplianceSpline::kLinear, ComplianceSpline::kLog})
    for (auto ends : {SplineEnds::kNotAKnot, SplineEnds::kNatural, SplineEnds::kPeriodic}) {
      if (compliance == ComplianceSpline::kLog && !rc.chain.has_vsa()) continue;
      const JointPathSpline s(uneven_knots(6, 0.25, 5), ends);
      const SplineCoordinates coords(rc.chain, compliance);
      const PathCost cost(rc.chain, rikc::Criterion::kActuatorVelocity, s, 4, coords);
      const int m = s.independent_nodes(), n = rc.chain.joint_coordinates();
      Eigen::MatrixXd Y(m, n);
      for (int i = 0; i < m; ++i) Y.row(i) = Eigen::VectorXd(testing::random_configuration(rc.chain, rng)).transpose();
      // compliances that vary but stay well above zero between the nodes as well
      if (rc.chain.has_vsa())
        for (int i = 0; i < m; ++i)
          for (int c = n / 2; c < n; ++c) Y(i, c) = 0.5 + 0.2 * std::sin(1.3 * i + c);
      Y = coords.to_spline(Y);
      Eigen::VectorXd shift = Eigen::VectorXd::Zero(n);
      if (ends == SplineEnds::kPeriodic) shift[0] = 2 * std::numbers::pi;
      Eigen::MatrixXd grad;
      cost.evaluate(Y, shift, &grad);
      double worst = 0.0, scale = 0.0;
      for (int i = 0; i < m; ++i)
        for (int c = 0; c < n; ++c) {
          const double h = 1e-6 * std::max(1.0, std::abs(Y(i, c)));
          Eigen::MatrixXd P = Y, M = Y;
          P(i, c) += h;
          M(i, c) -= h;
          const double fd = (cost.evaluate(P, shift) - cost.evaluate(M, shift)) / (2 * h);
          worst = std::max(worst, std::abs(fd - grad(i, c)));
          scale = std::max(scale, std::abs(fd));
        }
      EXPECT_LT(worst, 1e-6 * std::max(1.0, scale)) << rc.name << " ends " << static_cast<int>(ends) << " "
                                                     << to_string(compliance);
    }
}

// The compliances' log spline realises the same configurations at the nodes and never leaves
// q_c > 0 between them, even through nodes at the compliance limit 0.001 where a cubic in q_c
// undershoots past 0.
TEST(SplineCoordinates, TheLogComplianceSplineStaysPositiveWhereTheLinearOneDoesNot) {
  const rikc::PlanarChain chain = testing::robot_cases().front().chain.has_vsa() ? testing::robot_cases().front().chain
                                                                                 : testing::robot_cases()[1].chain;
  ASSERT_TRUE(chain.has_vsa());
  const int n = chain.joint_coordinates(), np = chain.kinematic_joints();
  const JointPathSpline s(uneven_knots(7, 0.2, 3));
  Eigen::MatrixXd Q = Eigen::MatrixXd::Constant(7, n, 0.5);
  // one compliance drops to the limit and rises steeply again: the cubic overshoots below 0
  const double qc[7] = {2.0, 1.0, 0.001, 0.001, 1.5, 3.0, 3.0};
  for (int i = 0; i < 7; ++i) Q(i, np) = qc[i];
  const Eigen::VectorXd none;
  for (auto compliance : {ComplianceSpline::kLinear, ComplianceSpline::kLog}) {
    const SplineCoordinates coords(chain, compliance);
    const Eigen::MatrixXd S = coords.to_spline(Q), M = s.second_derivatives(S, none);
    double lowest = 1e300, node_error = 0.0;
    Eigen::VectorXd q(n), qd(n);
    for (int j = 0; j <= 600; ++j) {
      s.evaluate(S, M, none, j / 600.0, q, &qd);
      coords.to_joint(q, qd);
      lowest = std::min(lowest, q[np]);
    }
    for (int i = 0; i < 7; ++i) {
      s.evaluate(S, M, none, s.times()[static_cast<size_t>(i)], q, &qd);
      coords.to_joint(q, qd);
      node_error = std::max(node_error, std::abs(q[np] - Q(i, np)) / Q(i, np));
    }
    EXPECT_LT(node_error, 1e-12) << to_string(compliance);
    if (compliance == ComplianceSpline::kLog)
      EXPECT_GT(lowest, 0.0);
    else
      EXPECT_LT(lowest, 0.0) << "the cubic in q_c no longer undershoots: this case tests nothing";
  }
  EXPECT_THROW((void)SplineCoordinates(chain, ComplianceSpline::kLog).to_spline(Eigen::MatrixXd::Zero(1, n)), InvalidInput);
  EXPECT_EQ(compliance_spline_from_string("log", "deform.compliance_spline"), ComplianceSpline::kLog);
  EXPECT_THROW((void)compliance_spline_from_string("cubic", "deform.compliance_spline"), InvalidInput);
}

}  // namespace
}  // namespace bb::deform
