// The toolkit's LDL^T behind Ipopt's MA27 convention (ldl_linear_solver.hpp): solves and inertia
// against dense references on random positive definite and indefinite matrices with a band and
// sparse rows, MA27's flags for a singular matrix, short workspaces and bad indices; then Ipopt
// with it on the deformation problems of test_sparse_deformation's kind (the dense form with the
// LDL^T, the sparse form with the block LDL^T of block_kkt_factorisation.hpp: the optima reached
// with MUMPS), and two threads deforming at once with the same results, to the bit, as one after
// the other.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <memory>
#include <numbers>
#include <random>
#include <thread>

#include "common/first_order_point.hpp"
#include "common/synthetic_self_motion.hpp"
#include "common/robots.hpp"
#include "deform/ipopt_deformation.hpp"
#include "deform/ldl_linear_solver.hpp"

namespace bb::deform {
namespace {

// A symmetric matrix of KKT shape [H J^T; J -delta I] (H banded, positive definite when `definite`,
// else indefinite; J random sparse; nj = 0: H alone, the dense form's shape), as triplets of either
// triangle, 1-based, with some entries split into two duplicates (MA27 sums them).
struct Triplets {
  int n = 0;
  std::vector<int> irn, icn;
  std::vector<double> a;
  Eigen::MatrixXd dense;
};

Triplets kkt(int nh, int nj, double delta, bool definite, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::bernoulli_distribution sparse(0.3), split(0.2);
  Triplets t;
  t.n = nh + nj;
  t.dense = Eigen::MatrixXd::Zero(t.n, t.n);
  for (int i = 0; i < nh; ++i)
    for (int j = std::max(0, i - 2); j <= i; ++j) t.dense(i, j) = i == j ? (definite ? 5.0 + u(rng) : 3.0 * u(rng)) : u(rng);
  for (int r = 0; r < nj; ++r) {
    t.dense(nh + r, (r * nh) / nj) = 1.0 + 0.5 * u(rng);  // full row rank
    for (int j = 0; j < nh; ++j)
      if (sparse(rng)) t.dense(nh + r, j) += u(rng);
    t.dense(nh + r, nh + r) = -delta;
  }
  for (int i = 0; i < t.n; ++i)
    for (int j = 0; j <= i; ++j) {
      if (t.dense(i, j) == 0.0 && i != j) continue;
      if (split(rng)) {
        t.irn.insert(t.irn.end(), {i + 1, i + 1}), t.icn.insert(t.icn.end(), {j + 1, j + 1});
        t.a.insert(t.a.end(), {0.25 * t.dense(i, j), 0.75 * t.dense(i, j)});
      } else {
        // the upper triangle is as good as the lower (the pattern is made symmetric)
        const bool upper = (i + j) % 3 == 0;
        t.irn.push_back(upper ? j + 1 : i + 1), t.icn.push_back(upper ? i + 1 : j + 1), t.a.push_back(t.dense(i, j));
      }
    }
  t.dense = t.dense.selfadjointView<Eigen::Lower>();
  return t;
}

// MA27 as Ipopt calls it: analyse, factorise into workspaces of the recommended size, solve.
struct Factorised {
  std::vector<int> iw, ikeep;
  std::vector<double> a;
  int info[20] = {}, maxfrt = 0, nsteps = 0;
};

Factorised factorise(const Triplets& t, double shrink_la = 1.0, double shrink_liw = 1.0) {
  Factorised f;
  int icntl[30];
  double cntl[5], ops = 0.0;
  ldl_ma27::initialise(icntl, cntl);
  int n = t.n, nz = static_cast<int>(t.a.size()), iflag = 0;
  int liw = 2 * (2 * nz + 3 * n + 1);
  std::vector<int> iw(static_cast<size_t>(liw)), iw1(2 * static_cast<size_t>(n));
  f.ikeep.resize(3 * static_cast<size_t>(n));
  ldl_ma27::analyse(&n, &nz, t.irn.data(), t.icn.data(), iw.data(), &liw, f.ikeep.data(), iw1.data(), &f.nsteps, &iflag,
                    icntl, cntl, f.info, &ops);
  if (f.info[0] != 0) return f;
  int la = static_cast<int>(shrink_la * f.info[4]);
  liw = static_cast<int>(shrink_liw * f.info[5]);
  f.a.assign(static_cast<size_t>(la), 0.0);
  f.iw.assign(static_cast<size_t>(liw), 0);
  std::copy(t.a.begin(), t.a.end(), f.a.begin());
  ldl_ma27::factorise(&n, &nz, t.irn.data(), t.icn.data(), f.a.data(), &la, f.iw.data(), &liw, f.ikeep.data(), &f.nsteps,
                      &f.maxfrt, iw1.data(), icntl, cntl, f.info);
  return f;
}

Eigen::VectorXd solve(Factorised& f, int n, const Eigen::VectorXd& b) {
  Eigen::VectorXd x = b;
  std::vector<double> w(static_cast<size_t>(f.maxfrt));
  std::vector<int> iw1(static_cast<size_t>(std::max(1, f.nsteps)));
  int icntl[30] = {};
  double cntl[5] = {};
  int la = static_cast<int>(f.a.size()), liw = static_cast<int>(f.iw.size());
  ldl_ma27::solve(&n, f.a.data(), &la, f.iw.data(), &liw, w.data(), &f.maxfrt, x.data(), iw1.data(), &f.nsteps, icntl, cntl);
  return x;
}

TEST(LdlLinearSolver, SolvesAndCountsNegativeEigenvaluesOfKktMatrices) {
  std::mt19937 rng(20261218);
  for (int trial = 0; trial < 40; ++trial) {
    const int nh = 5 + trial % 17, nj = trial % 2 == 0 ? 0 : trial % 7;  // half of them H alone: the dense form's shape
    const Triplets t = kkt(nh, nj, trial % 2 ? 1e-6 : 1e-2, trial % 3 == 0, rng);
    Factorised f = factorise(t);
    ASSERT_EQ(f.info[0], 0) << "trial " << trial;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(t.dense);
    const int negative = static_cast<int>((eig.eigenvalues().array() < 0.0).count());
    EXPECT_EQ(f.info[14], negative) << "trial " << trial;
    const Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(t.n, [&] { return std::uniform_real_distribution<double>(-1, 1)(rng); });
    const Eigen::VectorXd x = solve(f, t.n, b);
    // a backward-stable solve leaves a residual of a few eps ||A|| ||x||; without pivoting the
    // growth of L can cost some digits, and 1e-9 relative still leaves Ipopt's refinement nothing to do
    const double scale = t.dense.cwiseAbs().maxCoeff() * x.cwiseAbs().maxCoeff() + b.cwiseAbs().maxCoeff();
    EXPECT_LT((t.dense * x - b).cwiseAbs().maxCoeff(), 1e-9 * scale) << "trial " << trial;
    // a second solve with the same factors (Ipopt solves several right-hand sides per factorisation)
    const Eigen::VectorXd x2 = solve(f, t.n, 2.0 * b);
    EXPECT_TRUE(x2 == 2.0 * x) << "trial " << trial;  // exact: scaling by 2 commutes with every rounding
  }
}

TEST(LdlLinearSolver, FlagsASingularMatrixShortWorkspacesAndBadIndicesAsMa27Does) {
  std::mt19937 rng(7);
  Triplets t = kkt(6, 2, 1e-2, false, rng);
  // a zero last row and column (present on the diagonal, value 0): structurally fine, numerically singular
  t.n += 1;
  t.irn.push_back(t.n), t.icn.push_back(t.n), t.a.push_back(0.0);
  Factorised f = factorise(t);
  EXPECT_EQ(f.info[0], 3) << "IFLAG 3: singular";
  // INFO(2): the zero pivot's index in AMD's order; the zero row has no neighbour, and AMD orders
  // such a node first or last
  EXPECT_TRUE(f.info[1] == 0 || f.info[1] == t.n - 1) << f.info[1];
  t.n -= 1, t.irn.pop_back(), t.icn.pop_back(), t.a.pop_back();
  Factorised shortA = factorise(t, 0.9, 1.0), shortIW = factorise(t, 1.0, 0.9);
  EXPECT_EQ(shortA.info[0], -4);
  EXPECT_EQ(shortIW.info[0], -3);
  const Factorised ok = factorise(t);
  EXPECT_EQ(shortA.info[1], static_cast<int>(ok.a.size())) << "INFO(2): the size needed";
  EXPECT_EQ(shortIW.info[1], static_cast<int>(ok.iw.size()));
  t.irn[0] = t.n + 1;
  EXPECT_NE(factorise(t).info[0], 0) << "an index out of range";
}

// Ipopt's path after a singular matrix: the same analysis and workspaces, new values (perturbed),
// factorised again. A solve with the failed factors gives NaN, not half of them; the second
// factorisation solves and counts as if it were the first (LDL rewrites its column counts as it
// goes, so they must come from the analysis each time).
TEST(LdlLinearSolver, RefactorisesAfterAZeroPivotWithTheSameWorkspaces) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const Triplets good = kkt(8 + trial, 0, 0.0, trial % 2 == 0, rng);
    Triplets bad = good;
    // the first row and column zero (values; the pattern stays): a zero pivot wherever AMD puts it
    for (size_t e = 0; e < bad.a.size(); ++e)
      if (bad.irn[e] == 1 || bad.icn[e] == 1) bad.a[e] = 0.0;
    Factorised f = factorise(bad);
    ASSERT_EQ(f.info[0], 3) << trial;
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(good.n, -1.0, 2.0);
    EXPECT_TRUE(solve(f, good.n, b).array().isNaN().all()) << trial;
    // factorise the good values in the same arrays (as Ipopt does after perturbing)
    int icntl[30] = {}, n = good.n, nz = static_cast<int>(good.a.size());
    double cntl[5] = {};
    int la = static_cast<int>(f.a.size()), liw = static_cast<int>(f.iw.size());
    std::vector<int> iw1(2 * static_cast<size_t>(n));
    std::copy(good.a.begin(), good.a.end(), f.a.begin());
    ldl_ma27::factorise(&n, &nz, good.irn.data(), good.icn.data(), f.a.data(), &la, f.iw.data(), &liw, f.ikeep.data(),
                        &f.nsteps, &f.maxfrt, iw1.data(), icntl, cntl, f.info);
    ASSERT_EQ(f.info[0], 0) << trial;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(good.dense);
    EXPECT_EQ(f.info[14], static_cast<int>((eig.eigenvalues().array() < 0.0).count())) << trial;
    const Eigen::VectorXd x = solve(f, good.n, b);
    EXPECT_LT((good.dense * x - b).cwiseAbs().maxCoeff(), 1e-9 * (good.dense.cwiseAbs().maxCoeff() * x.cwiseAbs().maxCoeff() + 1.0))
        << trial;
  }
}

// Deformation problems as test_sparse_deformation's: smooth synthetic self-motion paths
// (common/synthetic_self_motion.hpp).
// Held by pointer: a problem refers to its chain and its own spline (not movable), so the chains
// outlive it too.
std::vector<std::unique_ptr<ReducedDeformation>> problems() {
  static const auto robots = testing::robot_cases();
  std::vector<std::unique_ptr<ReducedDeformation>> out;
  unsigned seed = 3;
  for (const auto& rc : robots) {
    if (rc.chain.has_gravity() || rc.chain.kinematic_joints() != 3 || rc.space.kind != rikc::TaskKind::kParticlePlanar) continue;
    for (auto boundary : {PathBoundary::kFree, PathBoundary::kFixed, PathBoundary::kPeriodic})
      for (int k : {9, 24}) {
        std::mt19937 rng(seed++);
        std::vector<double> t(static_cast<size_t>(k));
        for (int i = 0; i < k; ++i) t[static_cast<size_t>(i)] = static_cast<double>(i) / (k - 1);
        const bool periodic = boundary == PathBoundary::kPeriodic;
        std::vector<selfmotion::SelfMotionPath> paths;
        for (int i = 0; i < (periodic ? k - 1 : k); ++i) paths.push_back(synthetic_path(rc.chain, rng));
        Eigen::VectorXd shift = Eigen::VectorXd::Zero(rc.chain.joint_coordinates());
        if (periodic) shift[0] = 2 * std::numbers::pi;
        out.push_back(std::make_unique<ReducedDeformation>(rc.chain, rikc::Criterion::kActuatorVelocity, t, std::move(paths),
                                                           boundary, shift));
      }
  }
  return out;
}

TEST(LdlLinearSolver, IpoptReachesTheOptimaItReachesWithMumps) {
  const auto all = problems();
  ASSERT_GE(all.size(), 6u);
  for (size_t p = 0; p < all.size(); ++p)
    for (auto form : {DeformationForm::kSparse, DeformationForm::kDense}) {
      IpoptOptions mumps, ldl;
      mumps.form = ldl.form = form;
      mumps.linear_solver = LinearSolver::kMumps;
      ldl.linear_solver = LinearSolver::kLdl;
      const long before = ldl_ma27::factorisations(), before_block = ldl_ma27::block_factorisations();
      const DeformationResult a = deform_with_ipopt(*all[p], mumps);
      EXPECT_EQ(ldl_ma27::factorisations(), before) << "MUMPS asked for";
      EXPECT_EQ(ldl_ma27::block_factorisations(), before_block) << "MUMPS asked for";
      const DeformationResult b = deform_with_ipopt(*all[p], ldl);
      // the dense form runs with the LDL^T, the sparse form (constraints) with the block LDL^T
      if (form == DeformationForm::kDense) EXPECT_GT(ldl_ma27::factorisations(), before) << p;
      else EXPECT_GT(ldl_ma27::block_factorisations(), before_block) << p;
      EXPECT_FALSE(b.mumps_after_block) << p;
      ASSERT_TRUE(a.converged) << p << ": " << a.status;
      ASSERT_TRUE(b.converged) << p << ": " << b.status;
      std::string why;
      EXPECT_TRUE(first_order_point(*all[p], b.u, &why)) << p << " " << to_string(form) << ": " << why;
      // the two factorisations differ by rounding, so do the iterates, and the optima agree to
      // Ipopt's tolerance (1e-9 on the scaled KKT error; measured: costs to 1e-12 relative)
      EXPECT_NEAR(a.cost, b.cost, 1e-8 * std::max(1.0, a.cost)) << p << " " << to_string(form);
      EXPECT_LT((a.u - b.u).cwiseAbs().maxCoeff(), 1e-4) << p << " " << to_string(form);
    }
}

// Every block elimination distrusted (a bound 0 on the multipliers): each matrix is factorised
// again dense, in the workspace Ipopt enlarges on MA27's "LA too small" and calls again with; the
// optima are MUMPS's.
TEST(LdlLinearSolver, IpoptFactorisesDenseWhereTheBlockEliminationIsNotTrusted) {
  const auto all = problems();
  for (size_t p = 0; p < all.size(); p += 3) {
    IpoptOptions mumps, dense;
    mumps.form = dense.form = DeformationForm::kSparse;
    mumps.linear_solver = LinearSolver::kMumps;
    dense.block_max_growth = 0.0;
    const DeformationResult a = deform_with_ipopt(*all[p], mumps);
    const long before = ldl_ma27::dense_factorisations();
    const DeformationResult b = deform_with_ipopt(*all[p], dense);
    EXPECT_GE(ldl_ma27::dense_factorisations() - before, b.iterations) << p;
    EXPECT_FALSE(b.mumps_after_block) << p;
    ASSERT_TRUE(a.converged && b.converged) << p << ": " << a.status << " " << b.status;
    EXPECT_NEAR(a.cost, b.cost, 1e-8 * std::max(1.0, a.cost)) << p;
  }
}

// The MA27 entry points under a BlockKktScope: a matrix of another size than the groups (Ipopt's
// restoration phase) is refused as fatal, and the scope says why.
TEST(LdlLinearSolver, ABlockScopeRefusesAMatrixOfAnotherSize) {
  std::mt19937 rng(5);
  const Triplets t = kkt(12, 4, 0.0, true, rng);
  std::vector<int> groups(static_cast<size_t>(t.n + 3));
  for (size_t i = 0; i < groups.size(); ++i) groups[i] = static_cast<int>(i / 4);
  BlockKktScope scope(groups);
  const Factorised f = factorise(t);
  EXPECT_EQ(f.info[0], -1);
  EXPECT_TRUE(scope.failed());
  EXPECT_NE(scope.why().find("rows"), std::string::npos) << scope.why();
}

// A group whose Schur complement is exactly singular in a matrix that is not: the block LDL^T asks
// for the dense factorisation's workspace (MA27's "LA too small"), and, called again as Ipopt calls
// it, factorises dense: the inertia and the solution of the whole matrix.
TEST(LdlLinearSolver, ABlockScopeFactorisesDenseWhereAGroupIsSingular) {
  // rows a, lambda (group 0: [1 0; 0 0], singular) and b (group 1); K = [1 0 0; 0 0 1; 0 1 1]
  const std::vector<int> irn{1, 2, 3, 3}, icn{1, 2, 2, 3};
  const std::vector<double> values{1.0, 0.0, 1.0, 1.0};
  Eigen::Matrix3d K;
  K << 1, 0, 0, 0, 0, 1, 0, 1, 1;
  BlockKktScope scope({0, 0, 1});
  int icntl[30], n = 3, nz = 4, iflag = 0, nsteps = 0, maxfrt = 0, info[20] = {};
  double cntl[5], ops = 0.0;
  ldl_ma27::initialise(icntl, cntl);
  int liw = 100;
  std::vector<int> iw(100), iw1(6), ikeep(9);
  ldl_ma27::analyse(&n, &nz, irn.data(), icn.data(), iw.data(), &liw, ikeep.data(), iw1.data(), &nsteps, &iflag, icntl,
                    cntl, info, &ops);
  ASSERT_EQ(info[0], 0);
  int la = info[4];
  liw = info[5];
  std::vector<double> a(static_cast<size_t>(la));
  iw.assign(static_cast<size_t>(liw), 0);
  std::copy(values.begin(), values.end(), a.begin());
  ldl_ma27::factorise(&n, &nz, irn.data(), icn.data(), a.data(), &la, iw.data(), &liw, ikeep.data(), &nsteps, &maxfrt,
                      iw1.data(), icntl, cntl, info);
  ASSERT_EQ(info[0], -4);  // the dense workspace, please
  la = info[1];
  a.assign(static_cast<size_t>(la), 0.0);
  std::copy(values.begin(), values.end(), a.begin());
  ldl_ma27::factorise(&n, &nz, irn.data(), icn.data(), a.data(), &la, iw.data(), &liw, ikeep.data(), &nsteps, &maxfrt,
                      iw1.data(), icntl, cntl, info);
  ASSERT_EQ(info[0], 0);
  EXPECT_EQ(info[14], 1);  // eigenvalues 1 and (1 +- sqrt 5) / 2
  EXPECT_EQ(scope.dense_factorisations(), 1);
  Eigen::Vector3d x(1.0, 2.0, 3.0);
  const Eigen::Vector3d b = x;
  std::vector<double> w(static_cast<size_t>(maxfrt));
  ldl_ma27::solve(&n, a.data(), &la, iw.data(), &liw, w.data(), &maxfrt, x.data(), iw1.data(), &nsteps, icntl, cntl);
  EXPECT_LT((K * x - b).norm(), 1e-14);
  EXPECT_FALSE(scope.failed());
}

TEST(LdlLinearSolver, TwoThreadsDeformAtOnceWithTheResultsOfOneAfterTheOther) {
  const auto all = problems();
  for (auto form : {DeformationForm::kDense, DeformationForm::kSparse}) {
    IpoptOptions ldl;
    ldl.linear_solver = LinearSolver::kLdl;
    ldl.form = form;
    std::vector<DeformationResult> one(all.size()), two(all.size());
    for (size_t p = 0; p < all.size(); ++p) one[p] = deform_with_ipopt(*all[p], ldl);
    for (int round = 0; round < 3; ++round) {
      std::jthread other([&] {
        for (size_t p = 1; p < all.size(); p += 2) two[p] = deform_with_ipopt(*all[p], ldl);
      });
      for (size_t p = 0; p < all.size(); p += 2) two[p] = deform_with_ipopt(*all[p], ldl);
      other.join();
      for (size_t p = 0; p < all.size(); ++p) {
        EXPECT_EQ(one[p].cost, two[p].cost) << p << " " << to_string(form);
        EXPECT_EQ(one[p].iterations, two[p].iterations) << p;
        EXPECT_TRUE(one[p].u == two[p].u) << p;
      }
    }
  }
}

}  // namespace
}  // namespace bb::deform
