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
TEST(PathCost, GradientMatchesFiniteDifferences) {
  std::mt19937 rng(11);
  const auto cases = testing::robot_cases();
  for (const auto& rc : cases) {
    for (auto ends : {SplineEnds::kNotAKnot, SplineEnds::kNatural, SplineEnds::kPeriodic}) {
      const JointPathSpline s(uneven_knots(6, 0.25, 5), ends);
      const PathCost cost(rc.chain, rikc::Criterion::kActuatorVelocity, s);
      const int m = s.independent_nodes(), n = rc.chain.joint_coordinates();
      Eigen::MatrixXd Y(m, n);
      for (int i = 0; i < m; ++i) Y.row(i) = Eigen::VectorXd(testing::random_configuration(rc.chain, rng)).transpose();
      // compliances that vary but stay well above zero between the nodes as well
      if (rc.chain.has_vsa())
        for (int i = 0; i < m; ++i)
          for (int c = n / 2; c < n; ++c) Y(i, c) = 0.5 + 0.2 * std::sin(1.3 * i + c);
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
      EXPECT_LT(worst, 1e-6 * std::max(1.0, scale)) << rc.name << " ends " << static_cast<int>(ends);
    }
  }
}

}  // namespace
}  // namespace bb::deform
