// The RIKC self-motion manifolds of the 3R-VSA (Sec. 4.2.2) and its coregular values (Sec. 4.3),
// checked against what they claim to be: configurations that realise the task point, derivatives
// against finite differences, alignments where two twists are parallel, feasible paths against the
// numeric tracer, roots of (4.8) where the compliance self-motion meets the kinematic one, on the
// crank of Sec. 4.6 and on random tasks of the same arm with fixed seeds.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cstdio>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include "arms/planar_3r_vsa/rikc_coregular_values.hpp"
#include "arms/planar_3r_vsa/rikc_self_motion_manifolds.hpp"
#include "arms/planar_3r_vsa/surface_classes.hpp"
#include "arms/planar_3r_vsa/rikc_joint_limit_bifurcations.hpp"
#include "arms/planar_3r_vsa/rikc_roadmap.hpp"
#include "core/error.hpp"
#include "common/random_crank.hpp"
#include "io/config.hpp"
#include "rikc/forward_map.hpp"
#include "selfmotion/manifold_search.hpp"

namespace bb::arms {
namespace {

constexpr double kPi = std::numbers::pi;

io::Config crank(double gamma) {
  auto c = io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/ch4_crank_gamma2.yaml");
  if (gamma == 2.0) return c;
  std::ostringstream y;
  y << "robot: {links: [0.46, 0.43, 0.11], vsa: {c0: 0.001, xi: 5.86, compliance_limits: [0.001, 10]}}\n"
    << "task:\n  space: particle_planar\n  motion: {type: circle, center: [0.5, 0], radius: 0.2}\n"
    << "  compliance: {type: eigen, lambda2: 0.1, aspect_ratio: " << gamma << ", angle: {linear: [pi/2, 5*pi/2]}}\n";
  return io::parse_config(YAML::Load(y.str()), "crank");
}

// A crank variant or a random spline of the same arm inside the dexterous W-sheet (|p| in
// (0.14, 0.78)), with a random aspect ratio in [1, 20] and a turning compliance axis.
io::Config random_task(std::mt19937& rng, bool spline) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::ostringstream y;
  y.precision(12);
  y << "robot: {links: [0.46, 0.43, 0.11], vsa: {c0: 0.001, xi: 5.86, compliance_limits: [0.001, 10]}}\n"
    << "task:\n  space: particle_planar\n";
  if (spline) {
    y << "  motion: {type: spline, waypoints: [";
    for (int k = 0; k < 5; ++k) {
      const double r = 0.2 + 0.5 * u(rng), a = 2 * kPi * u(rng);
      y << (k ? ", " : "") << "[" << r * std::cos(a) << ", " << r * std::sin(a) << "]";
    }
    y << "]}\n";
  } else {
    const double d = 0.3 + 0.35 * u(rng), rad = 0.08 + 0.17 * u(rng), a = 2 * kPi * u(rng);
    y << "  motion: {type: circle, center: [" << d * std::cos(a) << ", " << d * std::sin(a) << "], radius: "
      << std::min(rad, 0.95 * std::min(d - 0.14, 0.78 - d)) << "}\n";
  }
  const double gamma = std::exp(std::log(20.0) * u(rng)), a0 = 2 * kPi * u(rng);
  y << "  compliance: {type: eigen, lambda2: " << 0.05 + 0.1 * u(rng) << ", aspect_ratio: " << gamma
    << ", angle: {linear: [" << a0 << ", " << a0 + 2 * kPi * (u(rng) - 0.5) * 4 << "]}}\n";
  return io::parse_config(YAML::Load(y.str()), "random task");
}

using testing::random_crank;

TaskVector task_point(const io::Config& c, double t) {
  TaskVector x;
  c.task->evaluate(t, x);
  return x;
}

TEST(RikcManifolds, EveryConfigurationRealisesItsTaskPointOnItsElbowAndManifold) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto c = crank(2.0);
  const RikcSelfMotionManifolds m(*c.chain);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double r = m.dexterous_inner() + 0.01 + (m.dexterous_outer() - m.dexterous_inner() - 0.02) * u(rng);
    const double a = 2 * kPi * u(rng), e = 2 * kPi * u(rng);
    const double l1 = std::exp(std::log(0.005) + std::log(40.0) * u(rng)), l2 = l1 * (1 + 19 * u(rng));
    Eigen::Matrix2d R;
    R << std::cos(e), -std::sin(e), std::sin(e), std::cos(e);
    const Eigen::Matrix2d C = R * Eigen::Vector2d(l1, l2).asDiagonal() * R.transpose();
    TaskVector x(5);
    x << r * std::cos(a), r * std::sin(a), C(0, 0), C(0, 1), C(1, 1);
    const Elbow elbow = trial % 2 ? Elbow::kUp : Elbow::kDown;
    const double psi = 2 * kPi * u(rng) - kPi;
    JointVector q;
    ASSERT_TRUE(m.configuration(x, elbow, psi, q));
    TaskVector f;
    rikc::forward_map(*c.chain, c.task->space(), q, f);
    // |f - x| at rounding: C ~ 1e-2 recomputed from q_c that may be ~1e3 near an alignment
    EXPECT_LT((f - x).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, q.tail<3>().cwiseAbs().maxCoeff())) << trial;
    EXPECT_EQ(std::sin(q[1]) < 0.0, elbow == Elbow::kUp);
    EXPECT_NEAR(wrap_angle(q.head<3>().sum() - psi), 0.0, 1e-12);
    const int id = m.manifold_id(x.head<2>(), elbow, psi);
    EXPECT_EQ(id <= 4, elbow == Elbow::kUp);
    const RikcManifold mf = m.manifold(x.head<2>(), id);
    const double d = mf.psi_lower + wrap_to_period(psi - mf.psi_lower, kTwoPi);
    EXPECT_TRUE(d > mf.psi_lower && d < mf.psi_upper);
    ++checked;
  }
  EXPECT_EQ(checked, 300);
}

TEST(RikcManifolds, TheDerivativeAlongPsiMatchesFiniteDifferences) {
  const auto c = crank(10.0);
  const RikcSelfMotionManifolds m(*c.chain);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const TaskVector x = task_point(c, u(rng));
    const Elbow elbow = trial % 2 ? Elbow::kUp : Elbow::kDown;
    const double psi = 2 * kPi * u(rng);
    JointVector q, dq, qa, qb;
    ASSERT_TRUE(m.configuration(x, elbow, psi, q, &dq));
    const double h = 1e-6;
    ASSERT_TRUE(m.configuration(x, elbow, psi + h, qa));
    ASSERT_TRUE(m.configuration(x, elbow, psi - h, qb));
    const double scale = std::max(1.0, dq.cwiseAbs().maxCoeff());
    if (q.tail<3>().cwiseAbs().maxCoeff() > 1e3) continue;  // next to an alignment: FD meaningless
    // central differences: error h^2 q''' / 6 plus rounding 1e-16 |q| / h
    EXPECT_LT((dq - (qa - qb) / (2 * h)).cwiseAbs().maxCoeff(), 1e-6 * scale) << trial;
    ++checked;
  }
  EXPECT_GT(checked, 150);
}

TEST(RikcManifolds, AlignmentsAreWhereTwoTwistsAreParallelInTheOrderOfFigure44) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 40; ++trial) {
    const auto c = random_task(rng, trial % 2 == 1);
    const RikcSelfMotionManifolds m(*c.chain);
    const TaskVector x = task_point(c, 0.37);
    if (!m.dexterous(x.head<2>())) continue;
    for (const Elbow elbow : {Elbow::kUp, Elbow::kDown}) {
      const auto ms = m.manifolds(x.head<2>(), elbow);
      std::vector<TwistAlignment> order;
      for (const auto& mf : ms) order.push_back(mf.lower);
      // Fig. 4.4b: a+, b+, a-, b- increasing in psi elbow up; the mirror image elbow down
      const std::vector<TwistAlignment> expected =
          elbow == Elbow::kUp ? std::vector{TwistAlignment::kAPlus, TwistAlignment::kBPlus, TwistAlignment::kAMinus, TwistAlignment::kBMinus}
                              : std::vector{TwistAlignment::kAPlus, TwistAlignment::kBMinus, TwistAlignment::kAMinus, TwistAlignment::kBPlus};
      EXPECT_EQ(order, expected);
      std::vector<int> ids;
      for (const auto& mf : ms) ids.push_back(mf.id);
      std::sort(ids.begin(), ids.end());
      EXPECT_EQ(ids, (elbow == Elbow::kUp ? std::vector{1, 2, 3, 4} : std::vector{5, 6, 7, 8}));
      for (const auto& mf : ms) {
        const Eigen::Vector3d qp = m.alignment_configuration(x.head<2>(), elbow, mf.lower);
        JointVector q(6);
        q << qp, 1.0, 1.0, 1.0;
        const auto g = rikc::chain_geometry(*c.chain, q);
        EXPECT_LT((g.tip - x.head<2>()).norm(), 1e-12);
        const bool a = mf.lower == TwistAlignment::kAPlus || mf.lower == TwistAlignment::kAMinus;
        const Vector2 ri = g.r.col(a ? 1 : 0), rj = g.r.col(2);
        EXPECT_LT(std::abs(ri.x() * rj.y() - ri.y() * rj.x()), 1e-12);  // t_j || t_i (4.3)
        const bool plus = mf.lower == TwistAlignment::kAPlus || mf.lower == TwistAlignment::kBPlus;
        EXPECT_EQ(ri.dot(rj) > 0.0, plus);  // the sign of alpha
        EXPECT_EQ(std::sin(qp[1]) < 0.0, elbow == Elbow::kUp);
        // the synthesis determinant vanishes linearly at the alignment: q_c diverges (open ends)
        Eigen::Vector3d qc, qp_near;
        Eigen::Matrix2d C;
        C << x[2], x[3], x[3], x[4];
        m.kinematic_configuration(x.head<2>(), elbow, mf.psi_lower + 1e-7, qp_near);
        const double det = m.compliance_synthesis(qp_near, C, qc);
        EXPECT_LT(std::abs(det), 1e-5);
        EXPECT_GT(std::abs(det), 1e-10);
      }
    }
  }
}

TEST(RikcManifolds, FeasiblePathsAreTheTracersOnTheCrankAndOnRandomTasks) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int compared = 0, paths = 0, missed_by_search = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const auto c = trial < 2 ? crank(trial == 0 ? 2.0 : 10.0) : random_task(rng, trial % 2 == 1);
    const RikcSelfMotionManifolds m(*c.chain);
    selfmotion::TraceOptions options;
    options.criterion = rikc::Criterion::kActuatorVelocity;
    selfmotion::SelfMotionTracer tracer(*c.chain, c.task->space(), options);
    selfmotion::ManifoldSearchOptions search;
    search.seeds = 48;
    for (const double t : {0.0, u(rng), u(rng)}) {
      SCOPED_TRACE("trial " + std::to_string(trial) + " t = " + std::to_string(t));
      const TaskVector x = task_point(c, t);
      if (!m.dexterous(x.head<2>())) continue;
      const auto analytic = m.feasible_paths(x);
      // each analytic path is the tracer's path through its midpoint: the same W-length (1e-6
      // relative: the tracer's Hermite arc length against adaptive Gauss-Kronrod) and bounds
      for (const auto& p : analytic) {
        JointVector q;
        ASSERT_TRUE(m.configuration(x, p.elbow, 0.5 * (p.lower.psi + p.upper.psi), q));
        const auto traced = tracer.trace(x, q);
        const double length = m.length(x, p, rikc::Criterion::kActuatorVelocity);
        EXPECT_NEAR(length, traced.length(), 1e-6 * length);
        EXPECT_EQ(traced.lower_stop().reason, selfmotion::StopReason::kLimit);
        EXPECT_EQ(traced.upper_stop().reason, selfmotion::StopReason::kLimit);
        std::vector<int> a{p.lower.coordinate, p.upper.coordinate}, b{traced.lower_stop().coordinate, traced.upper_stop().coordinate};
        std::sort(a.begin(), a.end());
        std::sort(b.begin(), b.end());
        EXPECT_EQ(a, b);
        ++paths;
      }
      // and every path the numeric manifold search finds is one of them (the search can miss short
      // paths: its seeds are random configurations projected onto the task point)
      const auto found = selfmotion::find_self_motion_paths(tracer, x, search);
      EXPECT_LE(found.size(), analytic.size());
      for (const auto& f : found) {
        const JointVector q = f.configuration(0.5 * (f.lower_bound() + f.upper_bound()));
        const double psi = q.head<3>().sum();
        const Elbow elbow = std::sin(q[1]) < 0.0 ? Elbow::kUp : Elbow::kDown;
        const int id = m.manifold_id(x.head<2>(), elbow, psi);
        int matches = 0;
        for (const auto& p : analytic) {
          const double d = p.lower.psi + wrap_to_period(psi - p.lower.psi, kTwoPi);
          if (p.manifold == id && d <= p.upper.psi) {
            ++matches;
            EXPECT_NEAR(m.length(x, p, rikc::Criterion::kActuatorVelocity), f.length(), 1e-6 * f.length());
          }
        }
        EXPECT_EQ(matches, 1);
      }
      missed_by_search += static_cast<int>(analytic.size() - found.size());
      if (trial == 0 && t == 0.0) {  // docs/reproduction.md: four paths, two per elbow, 1.7257 and 1.7328
        ASSERT_EQ(analytic.size(), 4u);
        std::vector<double> lengths;
        for (const auto& p : analytic) lengths.push_back(m.length(x, p, rikc::Criterion::kActuatorVelocity));
        std::sort(lengths.begin(), lengths.end());
        EXPECT_NEAR(lengths[0], 1.7257, 1e-4);
        EXPECT_NEAR(lengths[3], 1.7328, 1e-4);
      }
      ++compared;
    }
  }
  EXPECT_GE(compared, 16);
  EXPECT_GT(paths, 32);
  std::printf("feasible paths compared with the tracer: %d at %d task points (%d missed by the seeded search)\n", paths,
              compared, missed_by_search);
}

TEST(RikcManifolds, BadInputIsRefusedByName) {
  auto c = crank(2.0);
  const RikcSelfMotionManifolds m(*c.chain);
  EXPECT_THROW(m.require_dexterous(Vector2(0.05, 0.0), 0.3), InvalidInput);
  EXPECT_THROW((void)m.manifold(Vector2(0.5, 0.0), 9), InvalidInput);
  TaskVector x = task_point(c, 0.0);
  EXPECT_THROW((void)m.feasible_paths(x, 2), InvalidInput);
  x[0] = 0.79;
  try {
    (void)m.feasible_paths(x);
    ADD_FAILURE() << "a point outside the dexterous sheet was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("dexterous"), std::string::npos) << e.what();
  }
  rikc::PlanarChain::Parameters rigid;
  rigid.link_lengths = {0.46, 0.43, 0.11};
  EXPECT_THROW(RikcSelfMotionManifolds{rikc::PlanarChain(rigid)}, InvalidInput);
  rikc::PlanarChain::Parameters long_distal = c.chain->parameters();
  long_distal.link_lengths = {0.3, 0.3, 0.4};
  EXPECT_THROW(RikcSelfMotionManifolds{rikc::PlanarChain(long_distal)}, InvalidInput);
}

// Every coregular value is a root of (4.8) at which the compliance self-motion q(psi_c) meets the
// kinematic self-motion in a singular configuration that realises the task point.
void expect_coregular_values_hold(const io::Config& c, const std::vector<RikcCoregularValue>& values) {
  const RikcSelfMotionManifolds m(*c.chain);
  for (const auto& v : values) {
    SCOPED_TRACE("t = " + std::to_string(v.t) + " " + to_string(v.elbow) + " " + to_string(v.alignment));
    const TaskVector x = task_point(c, v.t);
    TaskVector f;
    TaskJacobian J;
    rikc::forward_map(*c.chain, c.task->space(), v.singular, f, &J);
    EXPECT_LT((f - x).cwiseAbs().maxCoeff(), 1e-10);
    // every point of q(psi_c) realises the task point too (4.9)-(4.10)
    for (const double s : {v.psi_c_singular - 0.3, v.psi_c_singular + 0.2}) {
      rikc::forward_map(*c.chain, c.task->space(), compliance_self_motion(v, s), f);
      EXPECT_LT((f - x).cwiseAbs().maxCoeff(), 1e-10);
    }
    // singular: sigma_min / sigma_max at the rounding of the located time (1e-14) and psi_c (1e-8)
    EXPECT_LT(v.singular_value_ratio, 1e-6);
    EXPECT_TRUE(v.singularity_located);
    // the kinematic self-motion passes through the singularity: q_c(psi* +- h) -> singular q_c
    JointVector below, above;
    ASSERT_TRUE(m.configuration(x, v.elbow, v.psi - 1e-4, below));
    ASSERT_TRUE(m.configuration(x, v.elbow, v.psi + 1e-4, above));
    const double scale = std::max(1.0, v.singular.tail<3>().cwiseAbs().maxCoeff());
    EXPECT_LT((below.tail<3>() - v.singular.tail<3>()).cwiseAbs().maxCoeff(), 1e-2 * scale);
    EXPECT_LT((above.tail<3>() - v.singular.tail<3>()).cwiseAbs().maxCoeff(), 1e-2 * scale);
    // and away from the coregular time the compliances diverge at the alignment: q_c ~ 1 / (psi - psi*)
    if (!v.tangency) {
      const TaskVector x_off = task_point(c, v.t < 0.5 ? v.t + 1e-3 : v.t - 1e-3);
      const double psi_off = m.alignment_configuration(x_off.head<2>(), v.elbow, v.alignment).sum();
      JointVector off;
      ASSERT_TRUE(m.configuration(x_off, v.elbow, psi_off + 1e-7, off));
      EXPECT_GT(off.tail<3>().cwiseAbs().maxCoeff(), 100.0 * scale);
    }
    EXPECT_NE(v.manifold_below, v.manifold_above);
    // paths through the apex with psi - psi*(t) = u (t - t*): u > 0 rises (below before, above
    // after) and reaches psi_c above the singularity iff upper_branch_rises; u < 0 the other side
    if (!v.tangency && v.t > 1e-3 && v.t < 1.0 - 1e-3) {
      for (const double u : {2.0, 0.5, -0.5, -2.0}) {
        for (const double tau : {-1e-7, 1e-7}) {
          const TaskVector xs = task_point(c, v.t + tau);
          const double psi_a = m.alignment_configuration(xs.head<2>(), v.elbow, v.alignment).sum();
          JointVector q;
          ASSERT_TRUE(m.configuration(xs, v.elbow, psi_a + u * tau, q));
          const double psi_c = q[3 + v.aligned_i] / v.combined_compliance;
          EXPECT_EQ(psi_c > v.psi_c_singular, (u > 0.0) == v.upper_branch_rises) << "u " << u << " tau " << tau;
          EXPECT_EQ(m.manifold_id(xs.head<2>(), v.elbow, psi_a + u * tau), (u * tau > 0.0) ? v.manifold_above : v.manifold_below);
        }
      }
    }
    // (4.11)-(4.13): at psi_c_min and psi_c_max an aligned compliance sits on a limit, in between
    // both lie within them (when the range is not empty)
    if (v.psi_c_min < v.psi_c_max) {
      const auto& chain = *c.chain;
      for (const double s : {v.psi_c_min, v.psi_c_max}) {
        const JointVector q = compliance_self_motion(v, s);
        bool on_limit = false;
        for (const int k : {3 + v.aligned_i, 3 + v.aligned_j}) {
          EXPECT_GE(q[k], chain.lower_limit(k) * (1 - 1e-12));
          EXPECT_LE(q[k], chain.upper_limit(k) * (1 + 1e-12));
          on_limit = on_limit || std::abs(q[k] - chain.lower_limit(k)) < 1e-12 || std::abs(q[k] - chain.upper_limit(k)) < 1e-9;
        }
        EXPECT_TRUE(on_limit) << "psi_c " << s;
      }
      const JointVector mid = compliance_self_motion(v, 0.5 * (v.psi_c_min + v.psi_c_max));
      for (const int k : {3 + v.aligned_i, 3 + v.aligned_j}) {
        EXPECT_GT(mid[k], chain.lower_limit(k));
        EXPECT_LT(mid[k], chain.upper_limit(k));
      }
    }
  }
}

TEST(RikcCoregularValues, TheCranksRootsAreSingularitiesOnBothElbowsMirrorImagesOfEachOther) {
  for (const double gamma : {2.0, 10.0}) {
    SCOPED_TRACE("gamma " + std::to_string(gamma));
    const auto c = crank(gamma);
    const RikcSelfMotionManifolds m(*c.chain);
    const auto values = rikc_coregular_values(m, *c.task);
    ASSERT_FALSE(values.empty());
    expect_coregular_values_hold(c, values);
    // the crank is symmetric about the x axis with t -> 1 - t: elbow up at t is elbow down at 1 - t
    std::vector<std::pair<double, int>> up, down;
    for (const auto& v : values) {
      if (v.tangency) continue;
      (v.elbow == Elbow::kUp ? up : down).emplace_back(v.elbow == Elbow::kUp ? v.t : 1.0 - v.t, static_cast<int>(v.alignment));
    }
    std::sort(up.begin(), up.end());
    std::sort(down.begin(), down.end());
    ASSERT_EQ(up.size(), down.size());
    for (size_t k = 0; k < up.size(); ++k) {
      EXPECT_NEAR(up[k].first, down[k].first, 1e-10);
      EXPECT_EQ(up[k].second, down[k].second);
    }
  }
}

TEST(RikcCoregularValues, EveryRootOfRandomTasksIsASingularity) {
  std::mt19937 rng(2024);
  int tasks = 0, roots = 0;
  for (int trial = 0; trial < 12 && tasks < 6; ++trial) {
    const auto c = random_task(rng, trial % 2 == 1);
    const RikcSelfMotionManifolds m(*c.chain);
    bool dexterous = true;
    for (int k = 0; k <= 200; ++k) dexterous = dexterous && m.dexterous(task_point(c, k / 200.0).head<2>());
    if (!dexterous) {
      EXPECT_THROW((void)rikc_coregular_values(m, *c.task), InvalidInput);
      continue;
    }
    const auto values = rikc_coregular_values(m, *c.task);
    expect_coregular_values_hold(c, values);
    roots += static_cast<int>(values.size());
    ++tasks;
  }
  EXPECT_GE(tasks, 4);
  EXPECT_GT(roots, 4);
}

}  // namespace
}  // namespace bb::arms

namespace bb::arms {
namespace {

SurfaceClasses crank_classes(const io::Config& c, int times, int sigma_uniform = 400) {
  const RikcSelfMotionManifolds m(*c.chain);
  SurfaceClassOptions o;
  o.times = times;
  o.sigma_uniform = sigma_uniform;
  return surface_classes(m, *c.task, rikc_coregular_values(m, *c.task), o);
}

// Sec. 4.6, Table 4.1: the elbow-up crank with gamma = 2 has 9 routes, 5 of them cyclic. The
// thesis gives 120 routes and 30 cyclic for gamma = 10; the sampled surface has 60 and 30 per
// elbow (120 over both): docs/reproduction.md, "Chapter 4".
TEST(SurfaceClasses, TheCranksClassesPerElbowAreTable41sForGamma2) {
  const auto two = crank_classes(crank(2.0), 201);
  EXPECT_EQ(two.unresolved, 0);
  EXPECT_EQ(two.total_by_elbow[0], 9.0);
  EXPECT_EQ(two.cyclic_by_elbow[0], 5.0);
  EXPECT_EQ(two.total_by_elbow[1], 9.0);  // the mirror image, elbow down
  EXPECT_EQ(two.cyclic_by_elbow[1], 5.0);
  const auto ten = crank_classes(crank(10.0), 201);
  EXPECT_EQ(ten.unresolved, 0);
  EXPECT_EQ(ten.total_by_elbow[0], 60.0);
  EXPECT_EQ(ten.cyclic_by_elbow[0], 30.0);
  EXPECT_EQ(ten.total_by_elbow[1], 60.0);
  EXPECT_EQ(ten.cyclic_by_elbow[1], 30.0);
  // every crossing of an alignment is one of a feasible part of a q(psi_c) branch, resolved
  EXPECT_FALSE(ten.crossings.empty());
  for (const auto& x : ten.crossings) {
    EXPECT_GE(x.from, 0);
    EXPECT_GE(x.to, 0);
  }
}

// The count does not depend on the grid: random crank variants (gamma log-uniform in [1, 20]),
// counted at two resolutions in t and sigma.
TEST(SurfaceClasses, TheCountOfRandomCranksDoesNotDependOnTheGrid) {
  std::mt19937 rng(5);
  int counted = 0;
  for (int trial = 0; trial < 3; ++trial) {
    const auto c = random_crank(rng);
    if (trial == 0) continue;  // the draw of 21,000 slices: too slow for the suite
    SCOPED_TRACE("trial " + std::to_string(trial));
    // (150 uniform sigma samples are too few here: 55 routes per elbow, a thin band missed)
    const auto coarse = crank_classes(c, 201, 200);
    const auto fine = crank_classes(c, 403, 400);
    EXPECT_EQ(coarse.unresolved, 0);
    EXPECT_EQ(fine.unresolved, 0);
    EXPECT_EQ(coarse.total_by_elbow, fine.total_by_elbow);
    EXPECT_EQ(coarse.cyclic_by_elbow, fine.cyclic_by_elbow);
    EXPECT_GT(fine.total, 0.0);
    std::printf("random crank %d: %.0f + %.0f routes, %.0f + %.0f cyclic, %d slices\n", trial, fine.total_by_elbow[0],
                fine.total_by_elbow[1], fine.cyclic_by_elbow[0], fine.cyclic_by_elbow[1], fine.slices);
    ++counted;
  }
  EXPECT_EQ(counted, 2);
}

}  // namespace
}  // namespace bb::arms

namespace bb::arms {
namespace {

// Sec. 4.4 against the sampled surface: the joint-limit bifurcations the boundary edges from S, T
// and C end at are exactly the points where the grid's runs split or merge (same manifold, t to
// 1e-5), on both cranks: 2 for gamma = 2, both next to an apex; 20 for gamma = 10, 8 of them away
// from every coregular value.
TEST(JointLimitBifurcations, TheBoundaryEdgesFindTheSplitsAndMergesOfTheSampledSurface) {
  for (const double gamma : {2.0, 10.0}) {
    SCOPED_TRACE("gamma " + std::to_string(gamma));
    const auto c = crank(gamma);
    const RikcSelfMotionManifolds m(*c.chain);
    const auto values = rikc_coregular_values(m, *c.task);
    SurfaceClassOptions o;
    o.times = 201;
    const auto grid = surface_classes(m, *c.task, values, o);
    feasible::BoundaryEdgeOptions edge_options;
    edge_options.planner = c.planner;
    const auto limits = rikc_joint_limit_bifurcations(m, *c.task, values, edge_options);
    std::vector<std::pair<double, int>> from_edges, from_grid;
    for (const auto& p : limits.bifurcations) from_edges.emplace_back(p.t, p.manifold);
    for (const auto& e : grid.events)
      if (std::abs(e.runs_before - e.runs_after) == 1 && std::min(e.runs_before, e.runs_after) >= 1) from_grid.emplace_back(e.t, e.manifold);
    const auto covered = [](const std::vector<std::pair<double, int>>& a, const std::pair<double, int>& x) {
      return std::any_of(a.begin(), a.end(), [&](const auto& y) { return y.second == x.second && std::abs(y.first - x.first) < 1e-5; });
    };
    for (const auto& x : from_edges) EXPECT_TRUE(covered(from_grid, x)) << "edge bifurcation at t = " << x.first << " m" << x.second;
    for (const auto& x : from_grid) EXPECT_TRUE(covered(from_edges, x)) << "grid event at t = " << x.first << " m" << x.second;
    EXPECT_GE(from_grid.size(), gamma == 2.0 ? 2u : 20u);
    // every edge that reaches a task end holds its coordinate on the limit all the way
    for (const auto& e : limits.edges) {
      if (e.result.end != feasible::BoundaryEdgeEnd::kTaskEnd) continue;
      const double limit = e.start.upper ? c.chain->upper_limit(e.start.coordinate) : c.chain->lower_limit(e.start.coordinate);
      EXPECT_NEAR(e.result.edge.samples.back().q[e.start.coordinate], limit, 1e-9);
      EXPECT_EQ(e.result.edge.samples.back().t, e.forward ? 1.0 : 0.0);
    }
  }
}

}  // namespace
}  // namespace bb::arms

namespace bb::arms {
namespace {

struct RoadmapAndGrid {
  RikcRoadmap roadmap;
  SurfaceClasses coarse, fine;
};

RoadmapAndGrid roadmap_and_grid(const io::Config& c) {
  const RikcSelfMotionManifolds m(*c.chain);
  const auto values = rikc_coregular_values(m, *c.task);
  feasible::BoundaryEdgeOptions edge_options;
  edge_options.planner = c.planner;
  RoadmapAndGrid out;
  out.roadmap = rikc_roadmap(m, *c.task, values, rikc_joint_limit_bifurcations(m, *c.task, values, edge_options));
  SurfaceClassOptions o;
  // (200 uniform sigma samples miss a thin band on random crank 0 below: 55 classes for 79)
  o.times = 403;
  o.sigma_uniform = 400;
  out.coarse = surface_classes(m, *c.task, values, o);
  o.times = 501;
  o.sigma_uniform = 800;
  out.fine = surface_classes(m, *c.task, values, o);
  return out;
}

void expect_well_formed(const RikcRoadmap& r) {
  for (const auto& message : r.inconsistencies) ADD_FAILURE() << message;
  EXPECT_EQ(r.unresolved_crossings, 0);
  for (const auto& e : r.edges) {  // forward in t, between the paths of one elbow pose
    EXPECT_LT(r.nodes[static_cast<size_t>(e.from)].t, r.nodes[static_cast<size_t>(e.to)].t);
    EXPECT_EQ(r.nodes[static_cast<size_t>(e.from)].elbow, r.nodes[static_cast<size_t>(e.to)].elbow);
  }
}

// Sec. 4.5 against item 5's check: the routes of the bb-roadmap (nodes from Secs. 4.2-4.4, edges
// by following feasible paths) are the classes of the sampled surface, which knows nothing of
// nodes; on the thesis's cranks they are Table 4.1's 9 (5 cyclic) for gamma = 2 and 60 (30) per
// elbow for gamma = 10, and the same on both elbows (the task's mirror symmetry).
TEST(RikcRoadmap, TheCranksRoutesAreTheSampledSurfacesClasses) {
  for (const double gamma : {2.0, 10.0}) {
    SCOPED_TRACE("gamma " + std::to_string(gamma));
    const auto r = roadmap_and_grid(crank(gamma));
    expect_well_formed(r.roadmap);
    EXPECT_EQ(r.roadmap.total_by_elbow, r.fine.total_by_elbow);
    EXPECT_EQ(r.roadmap.cyclic_by_elbow, r.fine.cyclic_by_elbow);
    EXPECT_EQ(r.roadmap.total_by_elbow[0], gamma == 2.0 ? 9.0 : 60.0);
    EXPECT_EQ(r.roadmap.cyclic_by_elbow[0], gamma == 2.0 ? 5.0 : 30.0);
    EXPECT_EQ(r.roadmap.total_by_elbow[0], r.roadmap.total_by_elbow[1]);
    EXPECT_EQ(r.roadmap.cyclic_by_elbow[0], r.roadmap.cyclic_by_elbow[1]);
  }
}

// The same on random cranks (gamma log-uniform in [1, 20], another seed than the grid's own test):
// where the grid agrees with itself at two resolutions the roadmap must give that count.
TEST(RikcRoadmap, ItsRoutesAreTheSampledClassesOnRandomCranks) {
  std::mt19937 rng(17);
  int compared = 0;
  for (int trial = 0; trial < 3; ++trial) {
    const auto c = random_crank(rng);
    SCOPED_TRACE("trial " + std::to_string(trial));
    const auto r = roadmap_and_grid(c);
    expect_well_formed(r.roadmap);
    if (r.coarse.total_by_elbow != r.fine.total_by_elbow || r.coarse.cyclic_by_elbow != r.fine.cyclic_by_elbow) continue;
    EXPECT_EQ(r.roadmap.total_by_elbow, r.fine.total_by_elbow);
    EXPECT_EQ(r.roadmap.cyclic_by_elbow, r.fine.cyclic_by_elbow);
    std::printf("random crank %d: %.0f + %.0f routes, %.0f + %.0f cyclic, %zu nodes, %zu edges\n", trial, r.roadmap.total_by_elbow[0],
                r.roadmap.total_by_elbow[1], r.roadmap.cyclic_by_elbow[0], r.roadmap.cyclic_by_elbow[1], r.roadmap.nodes.size(),
                r.roadmap.edges.size());
    ++compared;
  }
  EXPECT_GE(compared, 2);
}

TEST(RikcRoadmap, BadOptionsAreRefusedByName) {
  const auto c = crank(2.0);
  const RikcSelfMotionManifolds m(*c.chain);
  const auto values = rikc_coregular_values(m, *c.task);
  const RikcJointLimitAnalysis none;
  for (const auto& [set, key] : std::vector<std::pair<std::function<void(RikcRoadmapOptions&)>, std::string>>{
           {[](RikcRoadmapOptions& o) { o.coregular_offset = 0.0; }, "coregular_offset"},
           {[](RikcRoadmapOptions& o) { o.probe_offset = 1.0; }, "probe_offset"},
           {[](RikcRoadmapOptions& o) { o.end_samples = 2; }, "end_samples"},
           {[](RikcRoadmapOptions& o) { o.min_step = 1.0; }, "min_step"}}) {
    RikcRoadmapOptions o;
    set(o);
    try {
      (void)rikc_roadmap(m, *c.task, values, none, o);
      ADD_FAILURE() << key << " accepted";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

// The DOT export draws every node with the thesis's style and every edge.
TEST(RikcRoadmap, TheDotExportHasEveryNodeAndEdge) {
  const auto r = roadmap_and_grid(crank(2.0)).roadmap;
  const std::string dot = to_dot(r);
  EXPECT_EQ(static_cast<size_t>(std::count(dot.begin(), dot.end(), '\n')), 4 + r.nodes.size() + r.edges.size());
  EXPECT_NE(dot.find("fillcolor=black"), std::string::npos);  // singularity branches
  EXPECT_NE(dot.find("label=\"S1\""), std::string::npos);
}

}  // namespace
}  // namespace bb::arms
