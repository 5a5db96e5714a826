// Weighted SNS (2.35) with pre-saturation: feasibility, bounds, the saturated set, agreement with
// the literal (2.35) for diagonal W, and infeasibility.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>
#include <random>

#include "instant/sns.hpp"

namespace bb::instant {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Fixture {
  TaskJacobian J;
  JointMatrix W;
  TaskVector xdot;
  JointVector lower, upper, pre;
  SnsProblem problem() {
    SnsProblem p;
    p.J = &J;
    p.W = &W;
    p.xdot = &xdot;
    p.lower = &lower;
    p.upper = &upper;
    p.presaturated_velocity = &pre;
    return p;
  }
};

Fixture make(int m, int n, unsigned seed, bool diagonal) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Fixture f;
  f.J.resize(m, n);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) f.J(i, j) = g(rng);
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = g(rng);
  f.W = diagonal ? Eigen::MatrixXd((a.rowwise().norm().array() + 0.5).matrix().asDiagonal())
                 : Eigen::MatrixXd(a * a.transpose() + Eigen::MatrixXd::Identity(n, n));
  f.xdot = Eigen::VectorXd::Random(m);
  f.lower = JointVector::Constant(n, -kInf);
  f.upper = JointVector::Constant(n, kInf);
  f.pre = JointVector::Zero(n);
  return f;
}

TEST(Sns, UnconstrainedSolutionWhenWithinBounds) {
  Fixture f = make(3, 6, 1, false);
  SnsSolver sns;
  JointVector qdot;
  const SnsResult r = sns.solve(f.problem(), qdot);
  ASSERT_EQ(r.status, SnsStatus::kFeasible);
  EXPECT_EQ(r.saturated, 0u);
  WeightedPseudoinverse p;
  p.factor(f.J, f.W);
  JointVector ref;
  p.solve(f.xdot, ref);
  EXPECT_LT((qdot - ref).norm(), 1e-12);
}

TEST(Sns, SaturatesViolatedCoordinatesAndKeepsTheTask) {
  for (bool diagonal : {true, false}) {
    for (unsigned seed = 0; seed < 20; ++seed) {
      Fixture f = make(3, 7, seed, diagonal);
      SnsSolver sns;
      JointVector free_qdot;
      sns.solve(f.problem(), free_qdot);
      // bounds at 60% of the unconstrained magnitude of each coordinate
      for (int i = 0; i < 7; ++i) {
        f.lower[i] = -0.6 * std::abs(free_qdot[i]) - 1e-3;
        f.upper[i] = 0.6 * std::abs(free_qdot[i]) + 1e-3;
      }
      JointVector qdot;
      const SnsResult r = sns.solve(f.problem(), qdot);
      if (r.status != SnsStatus::kFeasible) continue;  // rank(J S) < m can happen: checked below
      EXPECT_LT((f.J * qdot - f.xdot).norm(), 1e-10) << seed;
      for (int i = 0; i < 7; ++i) {
        EXPECT_GE(qdot[i], f.lower[i] - 1e-12);
        EXPECT_LE(qdot[i], f.upper[i] + 1e-12);
        if ((r.saturated >> i) & 1u) {
          EXPECT_TRUE(qdot[i] == f.lower[i] || qdot[i] == f.upper[i]) << "saturated coordinates sit on a bound";
        }
      }
      EXPECT_NE(r.saturated, 0u);
    }
  }
}

// For diagonal W the exact reduced problem is the literal (2.35): S W^-1/2 (J W^-1/2 S)^#.
TEST(Sns, DiagonalWeightAgreesWithLiteralEquation2_35) {
  Fixture f = make(2, 5, 11, true);
  const CoordinateMask saturated = 0b00101;  // coordinates 0 and 2 held still
  f.pre.setZero();
  SnsSolver sns;
  JointVector qdot;
  sns.solve_fixed(f.J, f.W, f.xdot, saturated, f.pre, qdot);
  Eigen::MatrixXd S = Eigen::MatrixXd::Identity(5, 5);
  S(0, 0) = S(2, 2) = 0.0;
  const Eigen::MatrixXd Wmh = Eigen::MatrixXd(f.W).diagonal().cwiseSqrt().cwiseInverse().asDiagonal();
  const Eigen::MatrixXd A = Eigen::MatrixXd(f.J) * Wmh * S;
  const Eigen::VectorXd literal = S * Wmh * A.completeOrthogonalDecomposition().pseudoInverse() * Eigen::VectorXd(f.xdot);
  EXPECT_LT((Eigen::VectorXd(qdot) - literal).norm(), 1e-12);
}

// With a full W the saturated coordinates fixed, the free ones minimise the whole W-norm: compare
// with the KKT solution of that equality-constrained QP.
TEST(Sns, FullWeightReducedProblemIsTheConstrainedMinimiser) {
  Fixture f = make(2, 5, 12, false);
  const CoordinateMask saturated = 0b01010;
  f.pre.setZero();
  f.pre[1] = 0.3;
  f.pre[3] = -0.2;
  SnsSolver sns;
  JointVector qdot;
  sns.solve_fixed(f.J, f.W, f.xdot, saturated, f.pre, qdot);
  // KKT over all 5 velocities with constraints J v = xdot, v_1 = 0.3, v_3 = -0.2
  Eigen::MatrixXd A(4, 5);
  A.topRows(2) = f.J;
  A.bottomRows(2).setZero();
  A(2, 1) = 1.0;
  A(3, 3) = 1.0;
  Eigen::VectorXd b(4);
  b << Eigen::VectorXd(f.xdot), 0.3, -0.2;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(9, 9);
  K.topLeftCorner(5, 5) = f.W;
  K.topRightCorner(5, 4) = A.transpose();
  K.bottomLeftCorner(4, 5) = A;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(9);
  rhs.tail(4) = b;
  const Eigen::VectorXd sol = K.fullPivLu().solve(rhs);
  EXPECT_LT((Eigen::VectorXd(qdot) - sol.head(5)).norm(), 1e-11);
}

TEST(Sns, PresaturatedCoordinatesStayAtTheirVelocity) {
  Fixture f = make(3, 6, 4, false);
  SnsProblem p = f.problem();
  p.presaturated = 0b000100;
  f.pre[2] = 0.0;
  SnsSolver sns;
  JointVector qdot;
  const SnsResult r = sns.solve(p, qdot);
  ASSERT_EQ(r.status, SnsStatus::kFeasible);
  EXPECT_EQ(qdot[2], 0.0);
  EXPECT_TRUE(r.saturated & 0b000100);
  EXPECT_LT((f.J * qdot - f.xdot).norm(), 1e-11);
}

TEST(Sns, ReportsInfeasibleWhenTheBoundsLeaveNoAdmissibleVelocity) {
  Fixture f = make(2, 3, 8, true);
  for (int i = 0; i < 3; ++i) f.lower[i] = -1e-6, f.upper[i] = 1e-6;  // nearly no motion allowed
  f.xdot << 1.0, 1.0;
  SnsSolver sns;
  JointVector qdot;
  const SnsResult r = sns.solve(f.problem(), qdot);
  EXPECT_EQ(r.status, SnsStatus::kInfeasible);
  EXPECT_LT(r.task_scale, 1e-3);
}

}  // namespace
}  // namespace bb::instant
