// The block LDL^T (block_kkt_factorisation.hpp) against dense references: random KKT matrices of
// the sparse deformation's shape (groups of a node position, knot second derivatives and spline
// equations; chains open, cyclic and with not-a-knot ends; H definite or indefinite; zero and
// nonzero constraint diagonals), their solves and their inertia; singular matrices; the analysis's
// refusals; and the workspaces allocated once.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <random>

#include "deform/block_kkt_factorisation.hpp"

namespace bb::deform {
namespace {

struct Grouped {
  std::vector<int> group;
  std::vector<int> irn, icn;  // 1-based, either triangle
  std::vector<double> a;
  Eigen::MatrixXd dense;
};

enum class Chain { kOpen, kCyclic, kNotAKnot };

// knots groups: u (absent at fixed ends), M (nc), lambda (nc). H couples neighbouring knots, the
// constraint of knot r its own M (coefficient `diagonal`), its neighbours' M and u. Rows in Ipopt's
// order (u's, M's, then the constraints), so no group's rows are contiguous.
Grouped grouped_kkt(int knots, int nc, Chain chain, bool definite, double delta_c, std::mt19937& rng, double diagonal = 0.66) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<int> uvar(static_cast<size_t>(knots), -1);
  int nu = 0;
  for (int r = 0; r < knots; ++r)
    if (chain == Chain::kCyclic || (r > 0 && r + 1 < knots)) uvar[static_cast<size_t>(r)] = nu++;
  const int nx = nu + knots * nc, n = nx + knots * nc;
  auto mi = [&](int r, int c) { return nu + r * nc + c; };
  auto li = [&](int r, int c) { return nx + r * nc + c; };
  Grouped g;
  g.group.resize(static_cast<size_t>(n));
  for (int r = 0; r < knots; ++r) {
    if (uvar[static_cast<size_t>(r)] >= 0) g.group[static_cast<size_t>(uvar[static_cast<size_t>(r)])] = r;
    for (int c = 0; c < nc; ++c) g.group[static_cast<size_t>(mi(r, c))] = r, g.group[static_cast<size_t>(li(r, c))] = r;
  }
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
  auto neighbours = [&](int r) {
    std::vector<int> out;
    for (int d : {-1, 0, 1}) {
      int s = r + d;
      if (chain == Chain::kCyclic) s = (s + knots) % knots;
      if (s >= 0 && s < knots) out.push_back(s);
    }
    if (chain == Chain::kNotAKnot && (r == 0 || r == knots - 1)) out.push_back(r == 0 ? 2 : knots - 3);
    return out;
  };
  // H: per interval (r, r + 1) a random symmetric coupling of u and M
  for (int r = 0; r + 1 < knots + (chain == Chain::kCyclic ? 1 : 0); ++r) {
    const int s = (r + 1) % knots;
    std::vector<int> vars;
    for (int k : {r, s}) {
      if (uvar[static_cast<size_t>(k)] >= 0) vars.push_back(uvar[static_cast<size_t>(k)]);
      for (int c = 0; c < nc; ++c) vars.push_back(mi(k, c));
    }
    Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(static_cast<long>(vars.size()), static_cast<long>(vars.size()), [&] { return u(rng); });
    Eigen::MatrixXd local = definite ? Eigen::MatrixXd(B * B.transpose() * 0.3) : Eigen::MatrixXd(0.5 * (B + B.transpose()));
    for (size_t i = 0; i < vars.size(); ++i)
      for (size_t j = 0; j < vars.size(); ++j) K(vars[i], vars[j]) += local(static_cast<long>(i), static_cast<long>(j));
  }
  for (int i = 0; i < nx; ++i) K(i, i) += definite ? 0.5 : 0.0;
  for (int r = 0; r < knots; ++r)
    for (int c = 0; c < nc; ++c) {
      for (int s : neighbours(r)) {
        const double a = s == r ? diagonal : 0.15 * u(rng);
        K(li(r, c), mi(s, c)) += a, K(mi(s, c), li(r, c)) += a;
        if (uvar[static_cast<size_t>(s)] >= 0) {
          const double b = u(rng);
          K(li(r, c), uvar[static_cast<size_t>(s)]) += b, K(uvar[static_cast<size_t>(s)], li(r, c)) += b;
        }
      }
      K(li(r, c), li(r, c)) = -delta_c;
    }
  g.dense = K;
  std::bernoulli_distribution split(0.2), upper(0.3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) {
      if (K(i, j) == 0.0 && i != j) continue;
      const bool up = upper(rng);
      if (split(rng)) {  // duplicates: summed
        for (double part : {0.25, 0.75}) g.irn.push_back(up ? j + 1 : i + 1), g.icn.push_back(up ? i + 1 : j + 1), g.a.push_back(part * K(i, j));
      } else {
        g.irn.push_back(up ? j + 1 : i + 1), g.icn.push_back(up ? i + 1 : j + 1), g.a.push_back(K(i, j));
      }
    }
  return g;
}

TEST(BlockKktFactorisation, SolvesAndCountsNegativeEigenvaluesAsDenseReferencesDo) {
  std::mt19937 rng(20261225);
  int cases = 0;
  double largest_growth = 0.0, largest_residual = 0.0;
  for (Chain chain : {Chain::kOpen, Chain::kCyclic, Chain::kNotAKnot})
    for (int knots : {3, 5, 12, 30})
      for (int nc : {1, 3, 6})
        for (bool definite : {true, false})
          for (double delta_c : {0.0, 1e-8, 1e-2}) {
            if (chain == Chain::kNotAKnot && knots < 4) continue;
            const Grouped g = grouped_kkt(knots, nc, chain, definite, delta_c, rng);
            const int n = static_cast<int>(g.group.size());
            BlockKktFactorisation f;
            std::string why;
            ASSERT_TRUE(f.analyse(g.group, n, static_cast<int>(g.a.size()), g.irn.data(), g.icn.data(), &why)) << why;
            // a chain of groups: bandwidth 1 (open), 2 (cyclic, folded by the ordering; not-a-knot ends)
            EXPECT_LE(f.block_bandwidth(), chain == Chain::kOpen ? 1 : 2);
            std::vector<double> factors(f.factor_doubles());
            std::vector<int> pivots(f.factor_ints());
            const auto out = f.factorise(g.a.data(), factors.data(), pivots.data());
            const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(g.dense).eigenvalues();
            const double cond = ev.cwiseAbs().maxCoeff() / ev.cwiseAbs().minCoeff();
            if (cond > 1e10) continue;  // a random matrix near singular: not a reference
            const int negative = static_cast<int>((ev.array() < 0.0).count());
            ASSERT_EQ(out.status, BlockKktFactorisation::Status::kOk) << knots << " " << nc << " " << definite << " " << delta_c;
            EXPECT_EQ(out.negative, negative) << knots << " " << nc << " " << definite << " " << delta_c;
            const Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(n, [&] { return std::uniform_real_distribution<double>(-1, 1)(rng); });
            Eigen::VectorXd x = b;
            std::vector<double> work(static_cast<size_t>(n));
            f.solve(factors.data(), pivots.data(), x.data(), work.data());
            // these matrices are well scaled and well conditioned (cond <= 1e10): the multipliers
            // stay small (measured: at most 4.8e3) and the residual at rounding level (measured: 4.7e-15)
            const double residual = (g.dense * x - b).norm() / (g.dense.norm() * x.norm() + b.norm());
            largest_growth = std::max(largest_growth, out.growth);
            largest_residual = std::max(largest_residual, residual);
            EXPECT_LT(out.growth, 1e4) << knots << " " << nc << " " << definite << " " << delta_c;
            EXPECT_LT(residual, 1e-12) << knots << " " << nc << " growth " << out.growth;
            // the dense factorisation of the same matrix: the same inertia, and backward stable
            // (Bunch-Kaufman: the residual within 1e3 n eps, measured below 1e-14)
            std::vector<double> dense(f.dense_doubles());
            const auto whole = f.factorise_dense(g.a.data(), dense.data(), pivots.data());
            ASSERT_EQ(whole.status, BlockKktFactorisation::Status::kOk);
            EXPECT_EQ(whole.negative, negative);
            Eigen::VectorXd y = b;
            f.solve_dense(dense.data(), pivots.data(), y.data(), work.data());
            EXPECT_LT((g.dense * y - b).norm() / (g.dense.norm() * y.norm() + b.norm()), 1e3 * n * 2.2e-16);
            ++cases;
          }
  EXPECT_GT(cases, 150);
  std::printf("largest growth %g, residual %g over %d cases\n", largest_growth, largest_residual, cases);
}

TEST(BlockKktFactorisation, ReportsASingularMatrixAndTheRowsBeforeIt) {
  std::mt19937 rng(7);
  Grouped g = grouped_kkt(6, 3, Chain::kOpen, true, 0.0, rng);
  const int n = static_cast<int>(g.group.size());
  BlockKktFactorisation f;
  ASSERT_TRUE(f.analyse(g.group, n, static_cast<int>(g.a.size()), g.irn.data(), g.icn.data(), nullptr));
  std::vector<double> factors(f.factor_doubles());
  std::vector<int> pivots(f.factor_ints());
  // zero every constraint row: a structurally singular matrix
  for (size_t t = 0; t < g.a.size(); ++t)
    if (g.irn[t] > n - 18 || g.icn[t] > n - 18) g.a[t] = 0.0;
  const auto out = f.factorise(g.a.data(), factors.data(), pivots.data());
  EXPECT_EQ(out.status, BlockKktFactorisation::Status::kSingular);
  EXPECT_EQ(out.rank, 0);  // every group's constraint rows are zero: the first group in the order stops it
  g.a[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(f.factorise(g.a.data(), factors.data(), pivots.data()).status, BlockKktFactorisation::Status::kNotFinite);
}

TEST(BlockKktFactorisation, RefusesBadGroupsAndIndicesAndWideCouplings) {
  std::mt19937 rng(11);
  const Grouped g = grouped_kkt(8, 2, Chain::kOpen, true, 0.0, rng);
  const int n = static_cast<int>(g.group.size()), nz = static_cast<int>(g.a.size());
  BlockKktFactorisation f;
  std::string why;
  std::vector<int> short_groups(g.group.begin(), g.group.end() - 1);
  EXPECT_FALSE(f.analyse(short_groups, n, nz, g.irn.data(), g.icn.data(), &why));
  EXPECT_NE(why.find("grouped"), std::string::npos) << why;
  std::vector<int> gap = g.group;
  for (int& x : gap)
    if (x == 3) x = 9;  // group 3 empty
  EXPECT_FALSE(f.analyse(gap, n, nz, g.irn.data(), g.icn.data(), &why));
  EXPECT_NE(why.find("empty"), std::string::npos) << why;
  std::vector<int> irn = g.irn;
  irn[0] = n + 1;
  EXPECT_FALSE(f.analyse(g.group, n, nz, irn.data(), g.icn.data(), &why));
  EXPECT_NE(why.find("range"), std::string::npos) << why;
  // one group per row of a dense coupling: refused above the bandwidth limit
  std::vector<int> own(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) own[static_cast<size_t>(i)] = i;
  std::vector<int> r, c;
  for (int i = 1; i <= n; ++i)
    for (int j = 1; j <= i; ++j) r.push_back(i), c.push_back(j);
  EXPECT_FALSE(f.analyse(own, n, static_cast<int>(r.size()), r.data(), c.data(), &why, 8));
  EXPECT_NE(why.find("apart"), std::string::npos) << why;
}

}  // namespace
}  // namespace bb::deform
