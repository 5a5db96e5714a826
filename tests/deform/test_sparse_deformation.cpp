// The sparse form of the reduced deformation (sparse_deformation.hpp): the same cost as the
// reduced form on its feasible points, every derivative against central differences, and Ipopt's
// optimum equal to the dense form's, on synthetic self-motion paths (smooth curves through random
// configurations: the deformation's algebra does not need them to realise a task) of a rigid and a
// VSA arm (compliances keep W non-constant), with free, fixed and periodic ends, on uneven knots.
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "common/first_order_point.hpp"
#include "common/synthetic_self_motion.hpp"
#include "common/robots.hpp"
#include "deform/ipopt_deformation.hpp"
#include "deform/sparse_deformation.hpp"

namespace bb::deform {
namespace {

struct Case {
  std::string name;
  rikc::PlanarChain chain;
  PathBoundary boundary;
  ComplianceSpline compliance = ComplianceSpline::kLinear;
  rikc::Criterion criterion = rikc::Criterion::kActuatorVelocity;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const auto& rc : testing::robot_cases()) {
    if (rc.chain.has_gravity() || rc.chain.kinematic_joints() != 3 || rc.space.kind != rikc::TaskKind::kParticlePlanar) continue;
    for (auto b : {PathBoundary::kFree, PathBoundary::kFixed, PathBoundary::kFixedStart, PathBoundary::kPeriodic}) {
      out.push_back({rc.name + "_" + rikc::to_string(b), rc.chain, b});
      // the joint compliances' spline in log q_c too (spline_coordinates.hpp): under the actuator
      // criterion their weight is constant in s; under the joint-velocity one it is q_c^2 = e^2s
      if (rc.chain.has_vsa())
        for (auto criterion : {rikc::Criterion::kActuatorVelocity, rikc::Criterion::kJointVelocity})
          out.push_back({rc.name + "_" + rikc::to_string(b) + (criterion == rikc::Criterion::kJointVelocity ? "_log_joint" : "_log_actuator"), rc.chain, b,
                         ComplianceSpline::kLog, criterion});
    }
  }
  return out;
}

ReducedDeformation make_problem(const Case& c, int k, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::vector<double> t(static_cast<size_t>(k));
  for (int i = 0; i < k; ++i) t[static_cast<size_t>(i)] = (i + (i > 0 && i < k - 1 ? jitter(rng) : 0.0)) / (k - 1);
  const bool periodic = c.boundary == PathBoundary::kPeriodic;
  std::vector<selfmotion::SelfMotionPath> paths;
  for (int i = 0; i < (periodic ? k - 1 : k); ++i) paths.push_back(synthetic_path(c.chain, rng));
  Eigen::VectorXd shift = Eigen::VectorXd::Zero(c.chain.joint_coordinates());
  if (periodic) shift[0] = 2 * std::numbers::pi;
  return ReducedDeformation(c.chain, c.criterion, t, std::move(paths), c.boundary, shift, c.compliance);
}

Eigen::VectorXd random_point(const SparseDeformation& sp, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.7, 0.7);
  Eigen::VectorXd x = sp.initial();
  for (int v = 0; v < sp.self_motion_variables(); ++v) x[v] = u(rng);
  for (int v = sp.self_motion_variables(); v < sp.variables(); ++v) x[v] *= 1.0 + 0.2 * u(rng);  // off the constraints
  return x;
}

TEST(SparseDeformation, CostEqualsTheReducedCostOnTheSplineEquations) {
  for (const auto& c : cases()) {
    const ReducedDeformation problem = make_problem(c, 11, 3);
    ASSERT_TRUE(problem.separable()) << c.name;
    const SparseDeformation sp(problem);
    std::mt19937 rng(5);
    Eigen::VectorXd u(problem.variables());
    for (int v = 0; v < u.size(); ++v) u[v] = std::uniform_real_distribution<double>(-0.7, 0.7)(rng);
    // x = [u; M(u)]: feasible, so the constraints vanish and the costs agree (rounding only)
    Eigen::VectorXd x(sp.variables());
    x.head(u.size()) = u;
    const Eigen::MatrixXd M = problem.spline().second_derivatives(problem.spline_nodes(u), problem.shift());
    for (int s = 0; s < M.rows(); ++s)
      for (int j = 0; j < M.cols(); ++j) x[u.size() + s * M.cols() + j] = M(s, j);
    SparseDeformation::NodeState st;
    sp.nodes(x, st);
    Eigen::VectorXd g(sp.constraints());
    sp.constraint_values(x, st, g.data());
    const double G = problem.cost(u);
    EXPECT_LT(g.cwiseAbs().maxCoeff(), 1e-10 * std::max(1.0, M.cwiseAbs().maxCoeff())) << c.name;
    EXPECT_NEAR(sp.objective(x, st, nullptr), G, 1e-12 * std::max(1.0, G)) << c.name;
  }
}

// Central differences with h = 1e-6 (truncation ~1e-12 |f'''|, rounding ~1e-10 |f|); the paths'
// psi-splines are C^2 between their samples and the random points lie between them. Bound: 1e-6
// relative to the largest derivative, far below what a wrong or missing term gives (>= 1e-3).
TEST(SparseDeformation, DerivativesMatchFiniteDifferences) {
  for (const auto& c : cases()) {
    const ReducedDeformation problem = make_problem(c, 8, 7);
    const SparseDeformation sp(problem);
    std::mt19937 rng(9);
    const Eigen::VectorXd x = random_point(sp, rng);
    const int nx = sp.variables(), ng = sp.constraints();
    Eigen::VectorXd lambda(ng);
    for (int j = 0; j < ng; ++j) lambda[j] = std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
    const double sigma = 0.7;
    // the Lagrangian's gradient sigma grad f + J^T lambda, and J itself
    auto parts = [&](const Eigen::VectorXd& y, Eigen::VectorXd& f_grad, Eigen::VectorXd& gvals, Eigen::MatrixXd& J) {
      SparseDeformation::NodeState st;
      sp.nodes(y, st);
      f_grad.resize(nx);
      sp.objective(y, st, f_grad.data());
      gvals.resize(ng);
      sp.constraint_values(y, st, gvals.data());
      std::vector<double> jv(sp.jacobian_rows().size());
      sp.jacobian_values(st, jv.data());
      J.setZero(ng, nx);
      for (size_t e = 0; e < jv.size(); ++e) J(sp.jacobian_rows()[e], sp.jacobian_cols()[e]) += jv[e];
    };
    Eigen::VectorXd grad0, g0;
    Eigen::MatrixXd J0;
    parts(x, grad0, g0, J0);
    SparseDeformation::NodeState st0;
    sp.nodes(x, st0);
    std::vector<double> hv(sp.hessian_rows().size());
    sp.hessian_values(x, st0, sigma, lambda.data(), hv.data());
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nx, nx);
    for (size_t e = 0; e < hv.size(); ++e) {
      const int r = sp.hessian_rows()[e], col = sp.hessian_cols()[e];
      ASSERT_GE(r, col) << "lower triangle";
      H(r, col) += hv[e];
      if (r != col) H(col, r) += hv[e];
    }
    double worst_grad = 0, scale_grad = 0, worst_jac = 0, scale_jac = 0, worst_h = 0, scale_h = 0;
    for (int v = 0; v < nx; ++v) {
      const double h = 1e-6;
      Eigen::VectorXd p = x, m = x;
      p[v] += h;
      m[v] -= h;
      SparseDeformation::NodeState sp_, sm_;
      sp.nodes(p, sp_);
      sp.nodes(m, sm_);
      const double fd = (sp.objective(p, sp_, nullptr) - sp.objective(m, sm_, nullptr)) / (2 * h);
      worst_grad = std::max(worst_grad, std::abs(fd - grad0[v]));
      scale_grad = std::max(scale_grad, std::abs(fd));
      Eigen::VectorXd gp, gm, cp, cm;
      Eigen::MatrixXd Jp, Jm;
      parts(p, gp, cp, Jp);
      parts(m, gm, cm, Jm);
      const Eigen::VectorXd jfd = (cp - cm) / (2 * h);
      worst_jac = std::max(worst_jac, (jfd - J0.col(v)).cwiseAbs().maxCoeff());
      scale_jac = std::max(scale_jac, jfd.cwiseAbs().maxCoeff());
      const Eigen::VectorXd lp = sigma * gp + Jp.transpose() * lambda, lm = sigma * gm + Jm.transpose() * lambda;
      const Eigen::VectorXd hfd = (lp - lm) / (2 * h);
      worst_h = std::max(worst_h, (hfd - H.col(v)).cwiseAbs().maxCoeff());
      scale_h = std::max(scale_h, hfd.cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst_grad, 1e-6 * std::max(1.0, scale_grad)) << c.name;
    EXPECT_LT(worst_jac, 1e-6 * std::max(1.0, scale_jac)) << c.name;
    EXPECT_LT(worst_h, 1e-6 * std::max(1.0, scale_h)) << c.name;
  }
}

// The reduced (dense) form's gradient and exact Hessian against central differences, h = 1e-6 (as
// above: 1e-6 relative covers truncation and rounding, a missing chain-rule term of the log
// compliance spline gives >= 1e-3).
TEST(ReducedDeformation, DerivativesMatchFiniteDifferencesInEverySplineCoordinate) {
  for (const auto& c : cases()) {
    const ReducedDeformation problem = make_problem(c, 8, 13);
    std::mt19937 rng(17);
    Eigen::VectorXd u(problem.variables()), g0;
    for (int v = 0; v < u.size(); ++v) u[v] = std::uniform_real_distribution<double>(-0.7, 0.7)(rng);
    problem.cost(u, &g0);
    Eigen::MatrixXd H;
    ASSERT_TRUE(problem.hessian(u, H)) << c.name;
    double worst_g = 0, scale_g = 0, worst_h = 0, scale_h = 0;
    for (int v = 0; v < u.size(); ++v) {
      const double h = 1e-6;
      Eigen::VectorXd p = u, m = u, gp, gm;
      p[v] += h;
      m[v] -= h;
      const double fd = (problem.cost(p, &gp) - problem.cost(m, &gm)) / (2 * h);
      worst_g = std::max(worst_g, std::abs(fd - g0[v]));
      scale_g = std::max(scale_g, std::abs(fd));
      const Eigen::VectorXd hfd = (gp - gm) / (2 * h);
      worst_h = std::max(worst_h, (hfd - H.col(v)).cwiseAbs().maxCoeff());
      scale_h = std::max(scale_h, hfd.cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst_g, 1e-6 * std::max(1.0, scale_g)) << c.name;
    EXPECT_LT(worst_h, 1e-6 * std::max(1.0, scale_h)) << c.name;
  }
}


TEST(SparseDeformation, IpoptReachesFirstOrderPointsAndTheDenseFormsOptimum) {
  for (const auto& c : cases()) {
    const ReducedDeformation problem = make_problem(c, 15, 11);
    IpoptOptions sparse, dense;
    sparse.form = DeformationForm::kSparse;
    dense.form = DeformationForm::kDense;
    const DeformationResult a = deform_with_ipopt(problem, sparse), b = deform_with_ipopt(problem, dense);
    ASSERT_TRUE(a.converged) << c.name << ": " << a.status;
    ASSERT_TRUE(b.converged) << c.name << ": " << b.status;
    std::string why;
    EXPECT_TRUE(first_order_point(problem, a.u, &why)) << c.name << " sparse: " << why;
    EXPECT_TRUE(first_order_point(problem, b.u, &why)) << c.name << " dense: " << why;
    EXPECT_LE(a.cost, a.cost_initial + 1e-12) << c.name;
    if (!c.chain.has_vsa()) {
      EXPECT_NEAR(a.cost, b.cost, 1e-8 * std::max(1.0, b.cost)) << c.name;
      EXPECT_LT((a.u - b.u).cwiseAbs().maxCoeff(), 1e-4) << c.name;
    }
  }
}

// kAuto (the default): the sparse form, continued in the dense form from its iterate once it has
// regularised crawl_iterations consecutive steps. At the default (100) none of these small problems
// crawls, so kAuto is the sparse solve itself; at crawl_iterations = 1 every problem whose first
// sparse step needs a regularised Hessian continues dense, and must reach a first-order point
// with the dense form's optimum (rigid arms; with VSAs the synthetic problems have several).
TEST(SparseDeformation, TheAutomaticFormContinuesDenseAfterACrawlAndReachesTheSameOptimum) {
  int continued = 0;
  for (const auto& c : cases()) {
    const ReducedDeformation problem = make_problem(c, 15, 11);
    IpoptOptions sparse, dense, automatic, eager;
    sparse.form = DeformationForm::kSparse;
    dense.form = DeformationForm::kDense;
    eager.crawl_iterations = 1;
    ASSERT_EQ(automatic.form, DeformationForm::kAuto);
    const DeformationResult a = deform_with_ipopt(problem, automatic), s = deform_with_ipopt(problem, sparse);
    EXPECT_FALSE(a.dense_after_sparse) << c.name;
    EXPECT_EQ(a.iterations, s.iterations) << c.name;
    EXPECT_EQ(a.cost, s.cost) << c.name;
    const DeformationResult e = deform_with_ipopt(problem, eager);
    ASSERT_TRUE(e.converged) << c.name << ": " << e.status;
    if (!e.dense_after_sparse) continue;
    ++continued;
    EXPECT_EQ(e.form, DeformationForm::kDense) << c.name;
    std::string why;
    EXPECT_TRUE(first_order_point(problem, e.u, &why)) << c.name << ": " << why;
    EXPECT_LE(e.cost, e.cost_initial + 1e-12) << c.name;
    if (!c.chain.has_vsa()) {
      const DeformationResult d = deform_with_ipopt(problem, dense);
      EXPECT_NEAR(e.cost, d.cost, 1e-8 * std::max(1.0, d.cost)) << c.name;
    }
  }
  EXPECT_GT(continued, 0) << "no problem regularised its first sparse step: the dense continuation went untested";
}

}  // namespace
}  // namespace bb::deform
