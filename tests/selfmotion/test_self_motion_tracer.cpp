// Self-motion tracing on the Ch. 3 arm (Sec. 3.7.1) against the analytic four-bar manifolds, its
// stops (closure, limits, singularity), the branches at a coregular value (Fig. 3.4), and the
// RIKC bifurcation of Fig. 4.5.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <Eigen/Cholesky>
#include <limits>
#include <numbers>
#include <random>

#include "common/robots.hpp"
#include "rikc/actuator_map.hpp"
#include "rikc/forward_map.hpp"
#include "rikc/thesis_models.hpp"
#include "selfmotion/manifold_search.hpp"
#include "arms/planar_3r/four_bar_self_motion.hpp"
#include "selfmotion/singular_branches.hpp"

namespace bb::selfmotion {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
const rikc::TaskSpace kPosition{rikc::TaskKind::kParticlePlanar, false};

Eigen::Matrix3d chapter3_weight() {
  return Eigen::Vector3d(1.0, 0.36, std::pow(4.0 / 15.0, 2)).asDiagonal();  // (3.15)
}

TaskVector point(double r, double angle) {
  TaskVector x(2);
  x << r * std::cos(angle), r * std::sin(angle);
  return x;
}

JointVector joint(const Eigen::Vector3d& q) {
  JointVector v(3);
  v = q;
  return v;
}

// Fig. 3.10: W-sheets bounded by d1 = 0.2, d2 = 1/3, d3 = 7/15 hold 2, 1, 2, 1 closed manifolds.
// The numeric length agrees with the analytic one to 1e-6 relative (the bound); the tracer's
// tolerances (1e-10 local error) and the spectrally accurate analytic quadrature both sit far below.
TEST(SelfMotionTracer, CountsAndLengthsOfTheManifoldsInEachWSheetMatchTheFourBar) {
  const rikc::PlanarChain chain = rikc::chapter3_arm();
  SelfMotionTracer tracer(chain, kPosition);
  const std::vector<std::pair<double, int>> sheets = {{0.1, 2}, {0.28, 1}, {0.4, 2}, {0.7, 1}};
  for (const auto& [r, expected] : sheets) {
    const TaskVector x = point(r, 0.3);
    const arms::FourBarSelfMotion analytic(0.4, 1.0 / 3.0, 4.0 / 15.0, Vector2(x[0], x[1]));
    ASSERT_EQ(static_cast<int>(analytic.manifolds().size()), expected) << "r = " << r;
    const auto found = find_self_motion_paths(tracer, x);
    ASSERT_EQ(static_cast<int>(found.size()), expected) << "r = " << r;
    for (const auto& path : found) {
      EXPECT_TRUE(path.closed()) << "r = " << r;
      EXPECT_EQ(path.lower_stop().reason, StopReason::kClosed);
      // which analytic manifold: the one the path's start lies on
      int k_match = -1;
      for (int k = 0; k < expected; ++k)
        for (int i = 0; i < 64 && k_match < 0; ++i)
          if (wrapped_difference(joint(analytic.configuration(k, 2 * kPi * i / 64)), path.configuration(0.0), 3).norm() < 0.2 &&
              path.project(joint(analytic.configuration(k, 2 * kPi * i / 64))).distance < 1e-6)
            k_match = k;
      ASSERT_GE(k_match, 0) << "the traced path lies on no analytic manifold, r = " << r;
      const double L = analytic.length(k_match, chapter3_weight());
      EXPECT_NEAR(path.length(), L, 1e-6 * L) << "r = " << r;
    }
  }
}

// The path is a C^1 cubic in psi through exact samples: between samples it stays on the task to
// the interpolation error (h^4 |q''''| / 384 with h <= 0.05), and its derivative has unit W-speed.
TEST(SelfMotionTracer, PathInterpolatesTheManifoldWithUnitSpeed) {
  const rikc::PlanarChain chain = rikc::chapter3_arm();
  SelfMotionTracer tracer(chain, kPosition);
  const TaskVector x = point(0.7, 1.0);
  const auto paths = find_self_motion_paths(tracer, x);
  ASSERT_EQ(paths.size(), 1u);
  const auto& path = paths[0];
  const Eigen::Matrix3d W = chapter3_weight();
  for (int i = 0; i <= 200; ++i) {
    const double psi = path.lower_bound() + path.length() * i / 200.0;
    TaskVector f;
    rikc::forward_map(chain, kPosition, path.configuration(psi), f);
    EXPECT_LT((f - x).norm(), 1e-6);
    const JointVector d = path.derivative(psi);
    EXPECT_NEAR(std::sqrt(d.dot(W * d)), 1.0, 1e-4);
  }
  // periodic: one length further is the same configuration up to whole turns
  const JointVector a = path.configuration(0.3), b = path.configuration(0.3 + path.length());
  EXPECT_LT(wrapped_difference(a, b, 3).norm(), 1e-9);
  // a configuration on the manifold projects onto it, also next to the seam of the closed path
  const auto p = path.project(path.configuration(1.234));
  EXPECT_NEAR(p.psi, 1.234, 1e-6);
  EXPECT_LT(p.distance, 1e-9);
  for (const double near_seam : {path.upper_bound() - 1e-3, path.lower_bound() + 1e-4}) {
    const auto s = path.project(path.configuration(near_seam));
    EXPECT_LT(s.distance, 1e-9) << near_seam;
  }
}

// project() finds the nearest point of the path (a safeguarded Newton iteration on the nearest
// sample's two segments): for random points near a closed path and an open one (seed 20261225), the
// same arc length as a dense scan of those segments (to two of the scan's 200,000 steps, for points
// within 1e-3 of the path), a distance no larger than the scan's,
// and the same answer for the point moved by whole turns, on the path re-based and turned.
TEST(SelfMotionTracer, ProjectionIsTheNearestPointOfThePath) {
  const rikc::PlanarChain chain = rikc::chapter3_arm();
  SelfMotionTracer tracer(chain, kPosition);
  std::mt19937 rng(20261225);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto closed = find_self_motion_paths(tracer, point(0.7, 1.0));
  ASSERT_EQ(closed.size(), 1u);
  TraceOptions cut;
  cut.max_arc_length = 0.8;
  SelfMotionTracer open_tracer(chain, kPosition, cut);
  const auto open = open_tracer.try_trace(point(0.7, 1.0), closed[0].configuration(0.4));
  ASSERT_TRUE(open.path);
  ASSERT_FALSE(open.path->closed());
  for (const SelfMotionPath* path : {&closed[0], &*open.path}) {
    const auto psi = path->arc_lengths();
    for (int trial = 0; trial < 100; ++trial) {
      const double at = path->lower_bound() + 0.5 * (1.0 + u(rng)) * path->length();
      JointVector q = path->configuration(at);
      const double offset = trial % 4 == 0 ? 0.0 : std::pow(10.0, -2.0 - 6.0 * std::abs(u(rng)));
      for (int i = 0; i < 3; ++i) q[i] += offset * u(rng);
      const auto p = path->project(q);
      // the dense scan of the segments next to p (p lies within one segment of the nearest sample)
      const size_t i = path->segment(p.psi);
      const double lo = psi[i > 0 ? i - 1 : 0], hi = psi[std::min(i + 2, psi.size() - 1)];
      double best = lo, best_d = kInfinity;
      for (int k = 0; k <= 200000; ++k) {
        const double s = lo + (hi - lo) * k / 200000.0;
        const double d = wrapped_difference(q, path->configuration(s), 3).norm();
        if (d < best_d) best_d = d, best = s;
      }
      EXPECT_LE(p.distance, best_d + 1e-15) << "trial " << trial;
      if (offset < 1e-3) {
        EXPECT_NEAR(p.psi, best, std::max(1e-9, 2.0 * (hi - lo) / 200000.0)) << "trial " << trial;
      }
      EXPECT_NEAR(p.distance, wrapped_difference(q, path->configuration(p.psi), 3).norm(), 1e-15);
      // whole turns of the point: the same projection
      JointVector turned = q;
      turned[0] += 2.0 * kPi, turned[2] -= 4.0 * kPi;
      const auto t = path->project(turned);
      EXPECT_NEAR(t.psi, p.psi, 1e-12) << "trial " << trial;
      EXPECT_NEAR(t.distance, p.distance, 1e-12);
      // the path re-based at c and turned: the arc length moves by c, the distance stays
      const double c = 0.3 * u(rng);
      JointVector turns = JointVector::Zero(3);
      turns[1] = 2.0 * kPi;
      const SelfMotionPath moved = path->rebased(c, turns);
      const auto r = moved.project(q + turns);
      EXPECT_NEAR(r.psi, p.psi - c, 1e-12) << "trial " << trial;
      EXPECT_NEAR(r.distance, p.distance, 1e-12);
      EXPECT_LT((moved.configuration(r.psi) - turns - path->configuration(p.psi)).norm(), 1e-12);
    }
  }
}

TEST(SelfMotionTracer, StopsAtAJointLimitNamingTheCoordinate) {
  const TaskVector x = point(0.7, 0.3);
  const arms::FourBarSelfMotion analytic(0.4, 1.0 / 3.0, 4.0 / 15.0, Vector2(x[0], x[1]));
  double widest = 0.0;  // the largest |q2| on the manifold; the limit cuts it at half of that
  for (int i = 0; i < 256; ++i) widest = std::max(widest, std::abs(analytic.configuration(0, 2 * kPi * i / 256)[1]));
  const double limit = 0.5 * widest;
  rikc::PlanarChain::Parameters params = rikc::chapter3_arm().parameters();
  params.joint_limits = {std::nullopt, rikc::JointInterval{-limit, limit}, std::nullopt};
  const rikc::PlanarChain chain(params);
  SelfMotionTracer tracer(chain, kPosition);
  JointVector q0;
  for (int i = 0; i < 64; ++i) {
    q0 = joint(analytic.configuration(0, 2 * kPi * i / 64));
    if (std::abs(q0[1]) < 0.5 * limit) break;
  }
  ASSERT_LT(std::abs(q0[1]), 0.5 * limit);
  const SelfMotionPath path = tracer.trace(x, q0);
  EXPECT_FALSE(path.closed());
  for (const SelfMotionStop* stop : {&path.lower_stop(), &path.upper_stop()}) {
    ASSERT_EQ(stop->reason, StopReason::kLimit);
    EXPECT_EQ(stop->coordinate, 1);
  }
  // both ends sit on the limits, to the location tolerance
  EXPECT_NEAR(std::abs(path.configuration(path.lower_bound())[1]), limit, 1e-9);
  EXPECT_NEAR(std::abs(path.configuration(path.upper_bound())[1]), limit, 1e-9);
  for (const auto& q : path.configurations()) EXPECT_LE(std::abs(q[1]), limit + 1e-12);
}

// Fig. 3.4: at a coregular value (|p| = d3 = 7/15) the self-motion through a regular point stops at
// the singularity both ways, located to 1e-10; the singularity is q = [q1, 0, pi] (Sec. 3.7.1).
// At the singularity two tangent lines cross; their four half-branches form two loops (the
// figure-eight), whose lengths add up to the analytic coregular self-motion.
TEST(SelfMotionTracer, CoregularSelfMotionIsAFigureEightThroughTheLocatedSingularity) {
  const rikc::PlanarChain chain = rikc::chapter3_arm();
  SelfMotionTracer tracer(chain, kPosition);
  JointVector q_s(3);
  q_s << 0.3, 0.0, kPi;
  TaskVector x;
  rikc::forward_map(chain, kPosition, q_s, x);
  ASSERT_NEAR(x.norm(), 7.0 / 15.0, 1e-15);

  const arms::FourBarSelfMotion analytic(0.4, 1.0 / 3.0, 4.0 / 15.0, Vector2(x[0], x[1]));
  const JointVector regular = joint(analytic.configuration(0, 0.3 + 1.0));  // away from the singular orientation
  const SelfMotionPath path = tracer.trace(x, regular);
  for (const SelfMotionStop* stop : {&path.lower_stop(), &path.upper_stop()}) EXPECT_EQ(stop->reason, StopReason::kSingularity);
  for (double psi : {path.lower_bound(), path.upper_bound()}) {
    EXPECT_LT(wrapped_difference(path.configuration(psi), q_s, 3).norm(), 1e-10);
    EXPECT_LT(tracer.relative_smallest_singular(path.configuration(psi)), 1e-10);
  }

  const SingularBranches b = trace_branches(tracer, x, q_s);
  ASSERT_EQ(b.directions.size(), 4u);
  ASSERT_EQ(b.branches.size(), 2u);  // two loops through the singular configuration
  double total = 0.0;
  for (const auto& branch : b.branches) {
    EXPECT_EQ(branch.upper_stop().reason, StopReason::kSingularity);
    total += branch.length();
  }
  const double analytic_total = analytic.length(0, chapter3_weight(), 1 << 20) + analytic.length(1, chapter3_weight(), 1 << 20);
  EXPECT_NEAR(total, analytic_total, 1e-6 * analytic_total);
  // the traced path is one of the two loops
  EXPECT_TRUE(std::abs(path.length() - b.branches[0].length()) < 1e-5 ||
              std::abs(path.length() - b.branches[1].length()) < 1e-5);
}

// Fig. 4.5: a 3R-VSA with twists 1 and 3 aligned (joint 3 pointing back along r_1) and compliances
// meeting the realisation condition is a singular RIKC configuration; four distinct branches leave
// it, one of them without kinematic motion (the compliance trade-off (4.9)-(4.10)).
TEST(SingularBranches, RikcBifurcationHasFourBranchesOneWithoutKinematicMotion) {
  const rikc::PlanarChain chain = rikc::three_r_vsa(false);
  const rikc::TaskSpace space{rikc::TaskKind::kParticlePlanar, true};
  // q3 chosen so that link 3 lies along the line from the base to the tip: r_1 || r_3
  const double q1 = 0.5, q2 = 1.2;
  // tip direction equals link 3 direction s3: choose s3 = angle of (p1 + p2 + l3 u(s3)) -> solve
  double s3 = 0.0;
  for (int it = 0; it < 100; ++it) {
    const Eigen::Vector2d p12(0.46 * std::cos(q1) + 0.43 * std::cos(q1 + q2), 0.46 * std::sin(q1) + 0.43 * std::sin(q1 + q2));
    s3 = std::atan2(p12.y(), p12.x());  // link 3 along the wrist direction: then r_1 = p || p3 = r_3
  }
  JointVector q(6);
  q << q1, q2, s3 - q1 - q2, 0.2, 0.3, 0.0;
  // the realisation condition is linear in q_c: choose qc3 so that J (5 x 6) loses rank
  auto smallest = [&](double qc3) {
    JointVector v = q;
    v[5] = qc3;
    TaskVector x;
    TaskJacobian J;
    rikc::forward_map(chain, space, v, x, &J);
    const Eigen::JacobiSVD<TaskJacobian> svd(J, Eigen::ComputeFullU);
    return std::pair{svd.singularValues()[4] / svd.singularValues()[0], svd.matrixU().col(4).eval()};
  };
  // g(qc3) = det of the 5x5 minors is linear in the compliances: find its root by the secant method
  auto g = [&](double qc3) {
    JointVector v = q;
    v[5] = qc3;
    TaskVector x;
    TaskJacobian J;
    rikc::forward_map(chain, space, v, x, &J);
    Eigen::MatrixXd M = J.leftCols(5);  // q_p, qc1, qc2 columns: singular iff the full J is (qc3's column is parallel to qc1's)
    return M.determinant();
  };
  double a = 0.05, b = 3.0;
  for (int it = 0; it < 60; ++it) {
    const double c = b - g(b) * (b - a) / (g(b) - g(a));
    a = b, b = c;
    if (std::abs(g(b)) < 1e-16) break;
  }
  q[5] = b;
  ASSERT_GT(q[5], 0.001);
  ASSERT_LT(smallest(q[5]).first, 1e-10);
  TaskVector x;
  rikc::forward_map(chain, space, q, x);
  SelfMotionTracer tracer(chain, space, {.max_arc_length = 5.0});
  const SingularBranches br = trace_branches(tracer, x, q);
  ASSERT_EQ(br.directions.size(), 4u);
  EXPECT_EQ(br.branches.size(), 4u);
  int without_kinematic_motion = 0;
  for (const auto& branch : br.branches) {
    const auto& qs = branch.configurations();
    double moved = 0.0;
    for (const auto& c : qs) moved = std::max(moved, (c.head(3) - q.head(3)).norm());
    if (moved < 1e-8) ++without_kinematic_motion;
  }
  EXPECT_EQ(without_kinematic_motion, 2);  // the two halves of the compliance-only coregular path
}

// The tangent (3.5) by cofactors: on every arm with one degree of redundancy (the rigid 3R arm:
// a cross product; the VSA arms, n = 6, m = 5: LU minors) at random configurations, against its
// definition computed densely: J dq = 0, unit W-speed, test = det [J W^-1/2; n^T] with
// n = W^1/2 dq, positive without a reference, and dq and test flipped by a reference against it.
// Tolerances: the cofactors and the dense determinant are both backward stable, 1e-10 relative
// leaves five digits of the 2 cond(J) eps rounding unused at these conditions (cond < 1e4).
// At the stretched-out 3R arm (rank 1) there is no tangent, and dq is left as it was.
TEST(SelfMotionTracer, TheTangentIsTheUnitNullVectorWithAPositiveDeterminant) {
  std::mt19937 rng(20261218);
  std::uniform_real_distribution<double> angle(-kPi, kPi), compliance(0.4, 1.0);
  int checked = 0;
  for (const auto& rc : testing::robot_cases()) {
    const int n = rc.chain.joint_coordinates(), m = rc.space.dim();
    if (n - m != 1) continue;
    SelfMotionTracer tracer(rc.chain, rc.space);
    for (int trial = 0; trial < 50; ++trial) {
      JointVector q(n);
      for (int c = 0; c < n; ++c) q[c] = c < rc.chain.kinematic_joints() ? angle(rng) : compliance(rng);
      TaskVector x;
      TaskJacobian J;
      rikc::forward_map(rc.chain, rc.space, q, x, &J);
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
      if (svd.singularValues()[m - 1] < 1e-3 * svd.singularValues()[0]) continue;  // near a singularity
      JointVector dq, back;
      double test = 0.0, test_back = 0.0;
      ASSERT_TRUE(tracer.tangent(q, nullptr, dq, &test)) << rc.name << " trial " << trial;
      JointMatrix W;
      rikc::weighting_matrix(rc.chain, rikc::Criterion::kActuatorVelocity, q, W);
      const Eigen::LLT<Eigen::MatrixXd> llt(W);  // W = L L^T, W^1/2 = L^T
      const Eigen::MatrixXd A = llt.matrixL().solve(Eigen::MatrixXd(J.transpose())).transpose();  // J L^-T
      const Eigen::VectorXd nvec = llt.matrixU() * Eigen::VectorXd(dq);
      Eigen::MatrixXd M(n, n);
      M.topRows(m) = A;
      M.row(m) = nvec.transpose();
      const double det = M.fullPivLu().determinant();
      EXPECT_LT((J * dq).cwiseAbs().maxCoeff(), 1e-10 * J.cwiseAbs().maxCoeff() * dq.cwiseAbs().maxCoeff()) << rc.name;
      EXPECT_NEAR(dq.dot(W * dq), 1.0, 1e-10) << rc.name;
      EXPECT_GT(test, 0.0) << rc.name;
      EXPECT_NEAR(test, det, 1e-10 * std::abs(det)) << rc.name;
      const JointVector ref = -dq;
      ASSERT_TRUE(tracer.tangent(q, &ref, back, &test_back));
      EXPECT_TRUE(back == -dq) << rc.name;
      EXPECT_EQ(test_back, -test) << rc.name;
      ++checked;
    }
  }
  EXPECT_GE(checked, 100) << "too few configurations checked";
  // the rigid 3R arm stretched out: J has rank 1 on the particle task
  for (const auto& rc : testing::robot_cases()) {
    if (rc.chain.joint_coordinates() != 3 || rc.space.dim() != 2) continue;
    SelfMotionTracer tracer(rc.chain, rc.space);
    JointVector dq = JointVector::Constant(3, 7.0);
    EXPECT_FALSE(tracer.tangent(JointVector::Zero(3), nullptr, dq)) << rc.name;
    EXPECT_TRUE(dq == JointVector::Constant(3, 7.0)) << rc.name;
  }
}

}  // namespace
}  // namespace bb::selfmotion
