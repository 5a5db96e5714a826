// The weighted pseudoinverse (2.6), the null-space form (2.8) and rank detection.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "instant/weighted_pseudoinverse.hpp"

namespace bb::instant {
namespace {

JointMatrix random_spd(int n, std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = g(rng);
  return a * a.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
}

TaskJacobian random_jacobian(int m, int n, std::mt19937& rng) {
  std::normal_distribution<double> g;
  TaskJacobian J(m, n);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) J(i, j) = g(rng);
  return J;
}

TEST(WeightedPseudoinverse, MatchesClosedFormForFullRank) {
  std::mt19937 rng(3);
  for (auto [m, n] : {std::pair{2, 3}, {5, 6}, {9, 10}, {5, 16}}) {
    const TaskJacobian J = random_jacobian(m, n, rng);
    const JointMatrix W = random_spd(n, rng);
    TaskVector b = Eigen::VectorXd::Random(m);
    WeightedPseudoinverse p;
    const auto info = p.factor(J, W);
    ASSERT_EQ(info.rank, m);
    JointVector v;
    p.solve(b, v);
    const Eigen::MatrixXd Wi = Eigen::MatrixXd(W).inverse();
    const Eigen::MatrixXd Jd = J;
    const Eigen::VectorXd closed = Wi * Jd.transpose() * (Jd * Wi * Jd.transpose()).inverse() * Eigen::VectorXd(b);  // (2.6)
    // relative to |v|: the condition numbers of these random problems stay below ~1e3
    EXPECT_LT((Eigen::VectorXd(v) - closed).norm(), 1e-10 * closed.norm());
    EXPECT_LT((J * v - b).norm(), 1e-11 * b.norm());
    // (2.8): admissible and W-closest to the preferred velocity
    const JointVector pref = Eigen::VectorXd::Random(n);
    JointVector w;
    p.solve_about(b, pref, w);
    EXPECT_LT((J * w - b).norm(), 1e-10 * b.norm());
    const Eigen::VectorXd expected = closed + (Eigen::MatrixXd::Identity(n, n) - Wi * Jd.transpose() * (Jd * Wi * Jd.transpose()).inverse() * Jd) * Eigen::VectorXd(pref);
    EXPECT_LT((Eigen::VectorXd(w) - expected).norm(), 1e-9 * expected.norm());
  }
}

// Full row rank but ill-conditioned (rows parallel but for a relative 10^-d): the QR of J W^-1/2
// gives the minimum-W-norm solution the SVD gives, to the rounding times the condition number (both
// orthogonal: forward error ~ eps cond(A); 100 eps cond allows for the sizes here), and
// rank_tolerance still separates full rank from rank deficient around its threshold.
TEST(WeightedPseudoinverse, IllConditionedFullRankIsSolvedAsAccuratelyAsBySvd) {
  std::mt19937 rng(17);
  for (const auto& [m, n] : {std::pair{2, 3}, {3, 4}, {5, 6}}) {
    for (int d = 2; d <= 8; ++d) {
      TaskJacobian J = random_jacobian(m, n, rng);
      J.row(m - 1) = J.row(0) + std::pow(10.0, -d) * J.row(m - 1);
      const JointMatrix W = random_spd(n, rng);
      const TaskVector b = Eigen::VectorXd::Random(m);
      WeightedPseudoinverse p;
      ASSERT_EQ(p.factor(J, W).rank, m) << m << " x " << n << ", 1e-" << d;
      JointVector v;
      p.solve(b, v);
      const Eigen::LLT<Eigen::MatrixXd> llt{Eigen::MatrixXd(W)};
      const Eigen::MatrixXd A = llt.matrixL().solve(Eigen::MatrixXd(J.transpose())).transpose();
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
      const double cond = svd.singularValues()[0] / svd.singularValues()[m - 1];
      const Eigen::VectorXd reference = llt.matrixU().solve(svd.solve(Eigen::VectorXd(b)));
      EXPECT_LT((Eigen::VectorXd(v) - reference).norm(), 100 * 2.2e-16 * cond * reference.norm())
          << m << " x " << n << ", 1e-" << d << ", cond " << cond;
    }
  }
  // exactly parallel rows: rank deficient, whichever factorisation looks first
  TaskJacobian J = random_jacobian(2, 3, rng);
  J.row(1) = 3.0 * J.row(0);
  WeightedPseudoinverse p;
  EXPECT_EQ(p.factor(J, random_spd(3, rng)).rank, 1);
}

// The rank is the pivoted decomposition's (as before session 21) on random J of every size, with
// rows scaled apart by up to 10^+-8 and one row within 10^-d of a combination of the others
// (d = 0..16), including rows whose scales hide a small singular value from the diagonal of an
// unpivoted R (rows (1e-6, 0, 0) and (1, 1e-6, 0): diagonal 1e-6 and 1e-6, condition 1e12)
TEST(WeightedPseudoinverse, DecidesTheRankAsThePivotedDecompositionDoes) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> exponent(-8.0, 8.0);
  std::uniform_int_distribution<int> digits(0, 16);
  constexpr double kTolerance = 1e-10;  // factor()'s default
  auto pivoted_rank = [&](const TaskJacobian& J, const JointMatrix& W) {
    const Eigen::LLT<Eigen::MatrixXd> llt{Eigen::MatrixXd(W)};
    const Eigen::MatrixXd A = llt.matrixL().solve(Eigen::MatrixXd(J.transpose())).transpose();
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod;
    cod.setThreshold(kTolerance);
    cod.compute(A);
    return static_cast<int>(cod.rank());
  };
  int deficient = 0, checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int m = 1 + trial % 5, n = m + 1 + trial % 3;
    TaskJacobian J = random_jacobian(m, n, rng);
    if (m >= 2) {
      const int d = digits(rng);
      J.row(m - 1) = 0.7 * J.row(0) - 0.2 * J.row(m - 2) + std::pow(10.0, -d) * J.row(m - 1);
    }
    if (trial % 2 == 1)
      for (int i = 0; i < m; ++i) J.row(i) *= std::pow(10.0, exponent(rng));
    const JointMatrix W = random_spd(n, rng);
    WeightedPseudoinverse p;
    const int expected = pivoted_rank(J, W);
    EXPECT_EQ(p.factor(J, W, kTolerance).rank, expected) << "trial " << trial << ", " << m << " x " << n;
    deficient += expected < m ? 1 : 0;
    ++checked;
  }
  EXPECT_GT(deficient, 20) << "too few rank-deficient cases to test the decision";
  TaskJacobian J(2, 3);
  J << 1e-6, 0, 0, 1, 1e-6, 0;
  const JointMatrix I = JointMatrix::Identity(3, 3);
  WeightedPseudoinverse p;
  EXPECT_EQ(p.factor(J, I, kTolerance).rank, pivoted_rank(J, I));
  EXPECT_EQ(p.factor(J, I, kTolerance).rank, 1);
}

TEST(WeightedPseudoinverse, DetectsRankDeficiency) {
  std::mt19937 rng(5);
  TaskJacobian J = random_jacobian(3, 5, rng);
  J.row(2) = 2.0 * J.row(0) - J.row(1);
  WeightedPseudoinverse p;
  EXPECT_EQ(p.factor(J, random_spd(5, rng)).rank, 2);
  EXPECT_FALSE(p.factor(J, -JointMatrix::Identity(5, 5)).positive_definite_weight);
}

}  // namespace
}  // namespace bb::instant

namespace bb::instant {
namespace {

// Rank deficient: the minimum-W-norm least-squares solution, as the Moore-Penrose pseudoinverse of
// J W^-1/2 gives it.
TEST(WeightedPseudoinverse, RankDeficientSolveIsTheMinimumNormLeastSquaresSolution) {
  std::mt19937 rng(9);
  TaskJacobian J = random_jacobian(3, 5, rng);
  J.row(2) = J.row(0) + J.row(1);
  const JointMatrix W = random_spd(5, rng);
  const TaskVector b = Eigen::VectorXd::Random(3);
  WeightedPseudoinverse p;
  const auto info = p.factor(J, W);
  ASSERT_EQ(info.rank, 2);
  EXPECT_LT(info.smallest_pivot, 1e-12 * info.largest_pivot);
  JointVector v;
  p.solve(b, v);
  const Eigen::MatrixXd L = Eigen::LLT<Eigen::MatrixXd>(Eigen::MatrixXd(W)).matrixL();
  const Eigen::MatrixXd A = Eigen::MatrixXd(J) * L.transpose().inverse();
  const Eigen::VectorXd expected =
      L.transpose().inverse() * A.completeOrthogonalDecomposition().pseudoInverse() * Eigen::VectorXd(b);
  EXPECT_LT((Eigen::VectorXd(v) - expected).norm(), 1e-10 * expected.norm());
}

// No hidden call order: a solve before factor() is refused, and factor() keeps its own copy of J,
// so the caller's matrix may change (or die) before solve_about.
TEST(WeightedPseudoinverse, SolvesNeedAFactorAndKeepNoReferenceToJ) {
  std::mt19937 rng(11);
  WeightedPseudoinverse p;
  const TaskVector b = Eigen::VectorXd::Random(2);
  JointVector v, v2;
  EXPECT_THROW(p.solve(b, v), InvalidInput);
  EXPECT_THROW(p.solve_about(b, JointVector::Zero(4), v), InvalidInput);
  TaskJacobian J = random_jacobian(2, 4, rng);
  const JointMatrix W = random_spd(4, rng);
  const JointVector preferred = Eigen::VectorXd::Random(4);
  p.factor(J, W);
  p.solve_about(b, preferred, v);
  J.setZero();  // the caller's J changes after the factor
  p.solve_about(b, preferred, v2);
  EXPECT_EQ(v, v2);
}

}  // namespace
}  // namespace bb::instant
