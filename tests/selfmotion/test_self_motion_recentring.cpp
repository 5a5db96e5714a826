// Re-centring a traced self-motion path (SelfMotionTracer::recentre), as the deformation does every
// round: against a fresh trace from the new centre on random configurations of the Ch. 3 arm and the
// 3R VSA arm (fixed seeds), on closed paths, at a joint limit, and for bad centres.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "core/error.hpp"
#include "common/random_arm_configuration.hpp"
#include "rikc/forward_map.hpp"
#include "rikc/thesis_models.hpp"
#include "selfmotion/self_motion_tracer.hpp"

namespace bb::selfmotion {
namespace {

using testing::Arm;
using testing::random_start;
using testing::task_error;

constexpr double kPi = std::numbers::pi;

// The largest distance between two paths' configurations at the same arc length over their common
// range (201 points).
double largest_difference(const SelfMotionPath& a, const SelfMotionPath& b) {
  const double lo = std::max(a.lower_bound(), b.lower_bound()), hi = std::min(a.upper_bound(), b.upper_bound());
  double worst = 0.0;
  for (int j = 0; j <= 200; ++j) {
    const double psi = lo + (hi - lo) * j / 200.0;
    worst = std::max(worst, wrapped_difference(a.configuration(psi), b.configuration(psi), a.angle_coordinates()).norm());
  }
  return worst;
}

// The largest task error of a path's samples, and of its interpolant at 201 points.
std::pair<double, double> task_errors(const Arm& arm, const SelfMotionPath& p, const TaskVector& x) {
  double samples = 0.0, interpolant = 0.0;
  for (const auto& q : p.configurations()) samples = std::max(samples, task_error(arm, q, x));
  for (int j = 0; j <= 200; ++j)
    interpolant = std::max(interpolant, task_error(arm, p.configuration(p.lower_bound() + p.length() * j / 200.0), x));
  return {samples, interpolant};
}

// On random starts of both arms, re-centring a path at a random arc length, five times in a row
// (each from the last, as the rounds of a deformation do), gives the path a fresh trace from the
// centre gives: the same stops, the same ends, the same curve, as much on the task.
// Measured (seed 20261225, 300 paths, 264 extended, 127 limit stops, a third of the centres at an
// end of the old path or 1e-8 inside it): ends within 7.5e-11 of the fresh trace's, all at limits
// (each located to 1e-10); configurations at the same arc length within 1.9e-6 (both interpolate
// samples up to 0.05 apart by Hermite cubics, whose error h^4 |d^4q/dpsi^4| / 384 reaches 1e-6; the
// fresh trace is no closer to the curve); asserted 1e-9 and 2e-5. Samples on the task as the fresh
// trace's (1e-12 by the Newton tolerance, 2e-10 at a limit, where the limited coordinate is set to
// the limit: asserted 1e-9), the interpolant to 1e-6 as a fresh path's
// (PathInterpolatesTheManifoldWithUnitSpeed). The centre is a sample (on the task to 1e-11, as a
// fresh trace's start), within 1e-5 in arc length of the one asked for; the old samples in range are
// kept bit for bit (284 of the 300 paths: a third or more of their samples; a fallback keeps none).
TEST(SelfMotionRecentring, ARecentredPathIsTheFreshTraceFromItsCentre) {
  const Arm arms[] = {{rikc::chapter3_arm(), rikc::TaskSpace{rikc::TaskKind::kParticlePlanar, false}},
                      {rikc::three_r_vsa(false), rikc::TaskSpace{rikc::TaskKind::kParticlePlanar, true}}};
  TraceOptions options;
  options.max_arc_length = 1.0;
  std::mt19937 rng(20261225);
  int compared = 0, extended = 0, limited = 0, reused = 0;
  double worst_end = 0.0, worst_q = 0.0, worst_sample = 0.0, worst_fresh_sample = 0.0, worst_interpolant = 0.0;
  for (const Arm& arm : arms) {
    SelfMotionTracer tracer(arm.chain, arm.space, options);
    for (int trial = 0; trial < 30; ++trial) {
      const auto start = random_start(arm, rng);
      auto first = tracer.try_trace(start.second, start.first);
      if (!first.path) continue;
      SelfMotionPath path = std::move(*first.path);
      for (int round = 0; round < 5; ++round) {
        // a random centre, or (as the deformation's re-centring has it) one at an end of the maximum
        // arc length or 1e-8 inside it
        double centre = std::uniform_real_distribution<double>(path.lower_bound(), path.upper_bound())(rng);
        const bool at_upper = trial % 2 == 1 && path.upper_stop().reason == StopReason::kMaxArcLength;
        const bool at_lower = trial % 2 == 0 && path.lower_stop().reason == StopReason::kMaxArcLength;
        if (round % 3 == 1 && (at_upper || at_lower)) centre = at_upper ? path.upper_bound() : path.lower_bound();
        if (round % 3 == 2 && (at_upper || at_lower)) centre = at_upper ? path.upper_bound() - 1e-8 : path.lower_bound() + 1e-8;
        const auto re = tracer.recentre(start.second, path, centre);
        ASSERT_TRUE(re.path) << re.message;
        const SelfMotionPath& r = *re.path;
        // the fresh trace from the re-centred path's centre (a sample; the old path's interpolant
        // there, or a sample less than 1e-5 from it)
        const JointVector from = r.configuration(0.0), along = r.derivative(0.0);
        EXPECT_LT(wrapped_difference(from, path.configuration(centre), r.angle_coordinates()).norm(), 1e-4);
        const auto fresh = tracer.try_trace(start.second, from, &along);
        if (!fresh.path) break;  // (the centre too near a singularity to start from)
        const SelfMotionPath& f = *fresh.path;
        ++compared;
        // the old samples reused, bit for bit, not traced again
        int kept = 0;
        const auto old_samples = path.configurations(), new_samples = r.configurations();
        for (const auto& c : new_samples)
          kept += std::find(old_samples.begin(), old_samples.end(), c) != old_samples.end() ? 1 : 0;
        if (3 * kept >= static_cast<int>(new_samples.size())) ++reused;
        EXPECT_EQ(r.closed(), f.closed());
        for (const auto& [a, b] : {std::pair{&r.lower_stop(), &f.lower_stop()}, std::pair{&r.upper_stop(), &f.upper_stop()}}) {
          EXPECT_EQ(a->reason, b->reason) << to_string(a->reason) << " against " << to_string(b->reason);
          if (a->reason == StopReason::kLimit) ++limited;
        }
        if (!r.closed()) {
          worst_end = std::max({worst_end, std::abs(r.lower_bound() - f.lower_bound()), std::abs(r.upper_bound() - f.upper_bound())});
          EXPECT_NEAR(r.lower_bound(), f.lower_bound(), 1e-9);
          EXPECT_NEAR(r.upper_bound(), f.upper_bound(), 1e-9);
        }
        if (r.upper_bound() > path.upper_bound() - centre + 1e-6 || r.lower_bound() < path.lower_bound() - centre - 1e-6) ++extended;
        const double d = largest_difference(r, f);
        worst_q = std::max(worst_q, d);
        EXPECT_LT(d, 2e-5);
        const auto [samples, interpolant] = task_errors(arm, r, start.second);
        worst_sample = std::max(worst_sample, samples);
        worst_fresh_sample = std::max(worst_fresh_sample, task_errors(arm, f, start.second).first);
        worst_interpolant = std::max(worst_interpolant, interpolant);
        EXPECT_LT(samples, 1e-9);
        EXPECT_LT(interpolant, 1e-6);
        EXPECT_LT(task_error(arm, r.configuration(0.0), start.second), 1e-11);  // the centre a sample, on the task
        path = r;
      }
    }
  }
  std::printf("recentred %d paths (%d extended, %d limit stops, %d with a third or more of their samples old): ends within %.2g, "
              "configurations within %.2g; samples on the task to %.2g (fresh traces %.2g), interpolants %.2g\n",
              compared, extended, limited, reused, worst_end, worst_q, worst_sample, worst_fresh_sample, worst_interpolant);
  EXPECT_GT(compared, 150);
  EXPECT_GT(reused, compared * 9 / 10);
  EXPECT_GT(extended, 50);
  EXPECT_GT(limited, 20);
}

// The Ch. 3 arm's self-motion path through q = (0.3, 1.1, -0.7), traced max_arc_length each way.
TraceOptions with_arc_length(double max_arc_length) {
  TraceOptions o;
  o.max_arc_length = max_arc_length;
  return o;
}
struct Ch3Path {
  rikc::PlanarChain chain = rikc::chapter3_arm();
  rikc::TaskSpace space{rikc::TaskKind::kParticlePlanar, false};
  SelfMotionTracer tracer;
  TaskVector x;
  SelfMotionPath path;
  explicit Ch3Path(double max_arc_length)
      : tracer(chain, space, with_arc_length(max_arc_length)), x(task_point()), path(tracer.trace(x, start())) {}
  static JointVector start() {
    JointVector q(3);
    q << 0.3, 1.1, -0.7;
    return q;
  }
  [[nodiscard]] TaskVector task_point() const {
    TaskVector v;
    rikc::forward_map(chain, space, start(), v);
    return v;
  }
};

// Re-centred on its own centre, a path keeps its samples: nothing is traced again.
TEST(SelfMotionRecentring, ThePathItsOwnCentreIsTheSameSamples) {
  Ch3Path c(0.8);
  ASSERT_FALSE(c.path.closed());
  const auto re = c.tracer.recentre(c.x, c.path, 0.0);
  ASSERT_TRUE(re.path);
  EXPECT_EQ(re.path->arc_lengths(), c.path.arc_lengths());
  EXPECT_EQ(re.path->configurations(), c.path.configurations());
}

// A closed path is only re-based: psi on the re-centred path is psi + centre on the old one, whole
// turns included (a centre more than a cycle away).
TEST(SelfMotionRecentring, AClosedPathIsOnlyReBased) {
  Ch3Path c(50.0);  // the manifold closes
  ASSERT_TRUE(c.path.closed());
  for (const double centre : {0.4, -2.3, 1.7 * c.path.length()}) {
    const auto re = c.tracer.recentre(c.x, c.path, centre);
    ASSERT_TRUE(re.path);
    EXPECT_TRUE(re.path->closed());
    EXPECT_EQ(re.path->arc_lengths().size(), c.path.arc_lengths().size());
    for (const double psi : {-0.5, 0.0, 0.9, 3.1})
      EXPECT_LT((re.path->configuration(psi) - c.path.configuration(psi + centre)).norm(), 1e-12) << centre << " " << psi;
  }
}

// An end the old path stopped at a joint limit stays where it was (in the new arc length), with its
// stop; the other end is cut.
TEST(SelfMotionRecentring, AnEndAtAJointLimitStays) {
  rikc::PlanarChain::Parameters params = rikc::chapter3_arm().parameters();
  params.joint_limits = {std::nullopt, rikc::JointInterval{-1.2, 1.2}, std::nullopt};
  const rikc::PlanarChain chain(params);
  const rikc::TaskSpace space{rikc::TaskKind::kParticlePlanar, false};
  TraceOptions options;
  options.max_arc_length = 1.0;
  SelfMotionTracer tracer(chain, space, options);
  // a start whose path reaches the limit on one side within the arc length
  std::mt19937 rng(7);
  int checked = 0;
  for (int trial = 0; trial < 200 && checked < 5; ++trial) {
    JointVector q(3);
    q << std::uniform_real_distribution<double>(-3, 3)(rng), std::uniform_real_distribution<double>(-1.15, 1.15)(rng),
        std::uniform_real_distribution<double>(-3, 3)(rng);
    TaskVector x;
    rikc::forward_map(chain, space, q, x);
    auto traced = tracer.try_trace(x, q);
    if (!traced.path || traced.path->upper_stop().reason != StopReason::kLimit ||
        traced.path->lower_stop().reason != StopReason::kMaxArcLength)
      continue;
    const SelfMotionPath& path = *traced.path;
    const double centre = 0.5 * path.upper_bound();
    const auto re = tracer.recentre(x, path, centre);
    ASSERT_TRUE(re.path);
    EXPECT_EQ(re.path->upper_stop().reason, StopReason::kLimit);
    EXPECT_EQ(re.path->upper_stop().coordinate, 1);
    EXPECT_DOUBLE_EQ(re.path->upper_bound(), path.upper_bound() - centre);
    EXPECT_EQ(re.path->lower_stop().reason, StopReason::kMaxArcLength);
    EXPECT_NEAR(re.path->lower_bound(), -1.0, 1e-12);
    EXPECT_LT((re.path->configuration(re.path->upper_bound()) - path.configuration(path.upper_bound())).norm(), 1e-15);
    ++checked;
  }
  EXPECT_EQ(checked, 5);
}

// A piece +-s cut from a whole traced component (SelfMotionPath::around: Step 3's node paths,
// bb.subtask_node_pieces) is the fresh trace of +-s from its centre: on random starts of both arms
// (seed 7), the component traced once (closed, or open between limits), then pieces around random
// centres, and pieces of those pieces. The same stops and ends as the fresh trace (ends at a limit
// the same configuration, ends at +-s within 1e-12 in arc length), the same curve to 2e-5 (both are
// Hermite interpolants of samples up to 0.05 apart, as in ARecentredPathIsTheFreshTraceFromItsCentre),
// the interpolant on the task to 1e-6; its samples' arc lengths increase from one end to the other;
// a piece of a piece is the piece of the component around the sum of the centres, to the bit; and a
// piece projects onto itself.
TEST(SelfMotionRecentring, APieceOfAWholeComponentIsTheFreshTraceOfItsHalfWidth) {
  const Arm arms[] = {{rikc::chapter3_arm(), rikc::TaskSpace{rikc::TaskKind::kParticlePlanar, false}},
                      {rikc::three_r_vsa(false), rikc::TaskSpace{rikc::TaskKind::kParticlePlanar, true}}};
  constexpr double s = 1.0;
  TraceOptions whole_options, piece_options;
  whole_options.max_arc_length = 1e3;
  piece_options.max_arc_length = s;
  std::mt19937 rng(7);
  int compared = 0, limited = 0, cut_both = 0;
  double worst_q = 0.0;
  for (const Arm& arm : arms) {
    SelfMotionTracer whole_tracer(arm.chain, arm.space, whole_options), tracer(arm.chain, arm.space, piece_options);
    for (int trial = 0; trial < 25; ++trial) {
      const auto start = random_start(arm, rng);
      const auto traced = whole_tracer.try_trace(start.second, start.first);
      if (!traced.path) continue;
      const SelfMotionPath& whole = *traced.path;
      if (whole.lower_stop().reason == StopReason::kMaxArcLength || whole.upper_stop().reason == StopReason::kMaxArcLength) continue;
      if (!whole.closed()) {
        EXPECT_THROW((void)whole.around(whole.upper_bound() + 0.1, s), InvalidInput);  // (a centre off the path)
      }
      for (int round = 0; round < 4; ++round) {
        const double centre = std::uniform_real_distribution<double>(whole.lower_bound(), whole.upper_bound())(rng);
        const SelfMotionPath piece = whole.around(centre, s);
        const auto fresh = tracer.try_trace(start.second, whole.configuration(centre), nullptr);
        if (!fresh.path) continue;  // (a centre too near a singularity to start from)
        // the fresh trace runs the other way where its start's tangent points against the component's
        const bool reversed = whole.derivative(centre).dot(fresh.path->derivative(0.0)) < 0.0;
        if (reversed) continue;
        const SelfMotionPath& f = *fresh.path;
        ++compared;
        ASSERT_EQ(piece.closed(), f.closed());
        for (const auto& [a, b] : {std::pair{&piece.lower_stop(), &f.lower_stop()}, std::pair{&piece.upper_stop(), &f.upper_stop()}}) {
          EXPECT_EQ(a->reason, b->reason) << to_string(a->reason) << " against " << to_string(b->reason);
          if (a->reason == StopReason::kLimit) ++limited;
        }
        if (!piece.closed()) {
          // an end at a limit: the same configuration (each located to 1e-10), at arc lengths that two
          // integrations from different starts put up to 6.7e-9 apart (seed 7; asserted 2e-8)
          const double tolerance_lower = piece.lower_stop().reason == StopReason::kMaxArcLength ? 1e-12 : 2e-8;
          const double tolerance_upper = piece.upper_stop().reason == StopReason::kMaxArcLength ? 1e-12 : 2e-8;
          EXPECT_NEAR(piece.lower_bound(), f.lower_bound(), tolerance_lower);
          EXPECT_NEAR(piece.upper_bound(), f.upper_bound(), tolerance_upper);
          if (piece.lower_stop().reason == StopReason::kLimit) {
            EXPECT_LT(wrapped_difference(piece.configuration(piece.lower_bound()), f.configuration(f.lower_bound()), 3).norm(), 1e-8);
          }
          if (piece.upper_stop().reason == StopReason::kLimit) {
            EXPECT_LT(wrapped_difference(piece.configuration(piece.upper_bound()), f.configuration(f.upper_bound()), 3).norm(), 1e-8);
          }
          if (piece.lower_stop().reason == StopReason::kMaxArcLength && piece.upper_stop().reason == StopReason::kMaxArcLength) ++cut_both;
        }
        const double d = largest_difference(piece, f);
        worst_q = std::max(worst_q, d);
        EXPECT_LT(d, 2e-5);
        EXPECT_LT(task_errors(arm, piece, start.second).second, 1e-6);
        const auto psi = piece.arc_lengths();
        ASSERT_GE(psi.size(), 2u);
        EXPECT_DOUBLE_EQ(psi.front(), piece.lower_bound());
        EXPECT_DOUBLE_EQ(psi.back(), piece.upper_bound());
        EXPECT_TRUE(std::is_sorted(psi.begin(), psi.end()) && std::adjacent_find(psi.begin(), psi.end()) == psi.end());
        EXPECT_EQ(piece.configurations().size(), psi.size());
        EXPECT_EQ(piece.sample_count(), psi.size());
        // a piece of the piece: the component's piece around the sum of the centres
        const double c2 = std::uniform_real_distribution<double>(piece.lower_bound(), piece.upper_bound())(rng);
        const SelfMotionPath twice = piece.around(c2, s), direct = whole.around(centre + c2, s);
        EXPECT_EQ(twice.lower_bound(), direct.lower_bound());
        EXPECT_EQ(twice.upper_bound(), direct.upper_bound());
        for (int j = 0; j <= 20; ++j) {
          const double at = twice.lower_bound() + twice.length() * j / 20.0;
          EXPECT_TRUE(twice.configuration(at) == direct.configuration(at)) << "trial " << trial << " at " << at;
        }
        // the piece projects onto itself
        const double inside = 0.3 * piece.upper_bound() + 0.7 * piece.lower_bound();
        const auto p = piece.project(piece.configuration(inside));
        EXPECT_NEAR(p.psi, inside, 1e-9);
        EXPECT_LT(p.distance, 1e-12);
      }
    }
  }
  std::printf("pieces %d (%d limit stops, %d cut at both ends): configurations within %.2g of a fresh trace's\n", compared,
              limited, cut_both, worst_q);
  EXPECT_GT(compared, 60);
  EXPECT_GT(limited, 10);
  EXPECT_GT(cut_both, 20);
}

// A closed component no longer than s is a piece of itself, whole (a trace of +-s closes on it).
TEST(SelfMotionRecentring, AShortClosedComponentIsItsOwnPiece) {
  const Arm arm{rikc::chapter3_arm(), rikc::TaskSpace{rikc::TaskKind::kParticlePlanar, false}};
  TraceOptions whole_options;
  whole_options.max_arc_length = 1e3;
  SelfMotionTracer tracer(arm.chain, arm.space, whole_options);
  std::mt19937 rng(3);
  const auto start = random_start(arm, rng);
  const auto traced = tracer.try_trace(start.second, start.first);
  ASSERT_TRUE(traced.path);
  ASSERT_TRUE(traced.path->closed());
  const SelfMotionPath& whole = *traced.path;
  const SelfMotionPath piece = whole.around(0.25 * whole.length(), 1.5 * whole.length());
  EXPECT_TRUE(piece.closed());
  EXPECT_EQ(piece.length(), whole.length());
  for (int j = 0; j <= 20; ++j) {
    const double at = -whole.length() + 3.0 * whole.length() * j / 20.0;
    EXPECT_LT(wrapped_difference(piece.configuration(at), whole.configuration(at + 0.25 * whole.length()), 3).norm(), 1e-12);
  }
  const SelfMotionPath shorter = whole.around(0.0, 0.25 * whole.length());
  EXPECT_FALSE(shorter.closed());
  EXPECT_NEAR(shorter.length(), 0.5 * whole.length(), 1e-12);
  EXPECT_THROW((void)whole.around(0.0, 0.0), InvalidInput);
}

TEST(SelfMotionRecentring, ACentreOffAnOpenPathIsRefusedNamingIt) {
  Ch3Path c(0.5);
  auto& tracer = c.tracer;
  const auto& x = c.x;
  const auto& path = c.path;
  for (const double centre : {0.7, -0.51, std::nan("")}) {
    try {
      (void)tracer.recentre(x, path, centre);
      ADD_FAILURE() << "accepted the centre " << centre;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("centre psi"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW((void)tracer.recentre(TaskVector::Zero(3), path, 0.0), InvalidInput);
}

}  // namespace
}  // namespace bb::selfmotion
