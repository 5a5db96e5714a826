// The self-motion atlas (SelfMotionAtlas): the whole component through a configuration, traced once
// from the first seed on it, on random task points of the Ch. 3 arm (closed manifolds) and the 3R VSA
// arm (open ones, between compliance limits), fixed seeds; the same paths whatever the order or the
// threads of the requests; unseeded components and unknown points.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <thread>

#include "core/error.hpp"
#include "common/random_arm_configuration.hpp"
#include "rikc/forward_map.hpp"
#include "rikc/thesis_models.hpp"
#include "selfmotion/self_motion_atlas.hpp"

namespace bb::selfmotion {
namespace {

using testing::Arm;
using testing::random_start;
using testing::task_error;

constexpr double kPi = std::numbers::pi;

Arm chapter3() { return {rikc::chapter3_arm(), rikc::TaskSpace{rikc::TaskKind::kParticlePlanar, false}}; }
Arm vsa() { return {rikc::three_r_vsa(false), rikc::TaskSpace{rikc::TaskKind::kParticlePlanar, true}}; }

bool same_bits(const SelfMotionPath& a, const SelfMotionPath& b) {
  return a.arc_lengths() == b.arc_lengths() && a.configurations() == b.configurations() && a.tangents() == b.tangents() &&
         a.closed() == b.closed();
}

// Configurations along the whole component through q (a fresh whole trace), `count` of them.
std::vector<JointVector> along(const Arm& arm, const TaskVector& x, const JointVector& q, int count) {
  SelfMotionTracer tracer(arm.chain, arm.space, TraceOptions{});
  const auto whole = tracer.try_trace(x, q);
  std::vector<JointVector> out;
  if (!whole.path) return out;
  for (int j = 0; j < count; ++j) {
    JointVector c = whole.path->configuration(whole.path->lower_bound() + whole.path->length() * (j + 0.5) / count);
    if (tracer.correct(x, c)) out.push_back(c);  // on the manifold, as a deformation's nodes are
  }
  return out;
}

// Every request on a seeded component gets that component, re-based at the request: its
// configuration at psi = 0 the request's (up to the Hermite interpolation of the whole trace, samples
// up to 0.05 apart, h^4 |d^4q/dpsi^4| / 384: measured 2.1e-7, asserted 1e-6), its samples' tangents
// and its stops those of the one trace from the seed (one path, re-based), every sample on the task (the tracer's Newton
// tolerance 1e-12; 2e-10 at a limit, where the limited coordinate is set onto it: asserted 1e-9).
// One trace per component (at the first request), every request served from it.
TEST(SelfMotionAtlas, EveryConfigurationOnASeededComponentGetsItsOneTrace) {
  std::mt19937 rng(20261225);
  int closed = 0, open = 0;
  double worst = 0.0;
  for (const Arm& arm : {chapter3(), vsa()}) {
    for (int trial = 0; trial < 12; ++trial) {
      const auto [q0, x] = random_start(arm, rng);
      const auto requests = along(arm, x, q0, 9);
      if (requests.size() != 9) continue;  // (a start next to a singularity)
      SelfMotionAtlas atlas(arm.chain, arm.space, TraceOptions{});
      atlas.add_point(x, {requests[4]});  // (a seed apart from the requests' own trace)
      std::optional<SelfMotionPath> first;
      for (const JointVector& q : requests) {
        const auto p = atlas.path_through(x, q);
        ASSERT_TRUE(p);
        worst = std::max(worst, (p->configuration(0.0) - q).norm());  // the same angles, not only modulo 2 pi
        if (!p->closed()) {  // (a closed path's projection may lie across its seam)
          EXPECT_LE(p->lower_bound(), 0.0);
          EXPECT_GE(p->upper_bound(), 0.0);
        }
        for (const auto& c : p->configurations()) EXPECT_LT(task_error(arm, c, x), 1e-9);
        EXPECT_NE(p->lower_stop().reason, StopReason::kMaxArcLength);
        if (!first) {
          first = *p;
          (p->closed() ? closed : open) += 1;
          continue;
        }
        EXPECT_EQ(p->closed(), first->closed());
        EXPECT_NEAR(p->length(), first->length(), 1e-12 * first->length());  // (psi moved by the centre: rounding)
        EXPECT_EQ(p->tangents(), first->tangents());
        EXPECT_EQ(p->lower_stop().reason, first->lower_stop().reason);
        EXPECT_EQ(p->upper_stop().reason, first->upper_stop().reason);
      }
      const auto c = atlas.counts();
      EXPECT_EQ(c.traced, 1);
      EXPECT_EQ(c.served, static_cast<long>(requests.size()));
      EXPECT_EQ(c.unseeded, 0);
    }
  }
  EXPECT_LT(worst, 1e-6);
  RecordProperty("worst_distance_at_psi_0", (std::ostringstream() << worst).str());
  EXPECT_GT(closed, 5);  // the Ch. 3 arm's manifolds (no limits)
  EXPECT_GT(open, 5);    // the VSA arm's (compliance limits)
}

// The paths depend on the seeds and the requests only: forward, backward, and from two threads at
// once, bit for bit the same.
TEST(SelfMotionAtlas, ThePathsDoNotDependOnTheOrderOrTheThreadsOfTheRequests) {
  std::mt19937 rng(7);
  const Arm arm = chapter3();
  std::vector<std::pair<TaskVector, std::vector<JointVector>>> points;
  for (int i = 0; i < 6; ++i) {
    const auto [q0, x] = random_start(arm, rng);
    auto requests = along(arm, x, q0, 5);
    if (requests.size() == 5) points.emplace_back(x, std::move(requests));
  }
  ASSERT_GE(points.size(), 4u);
  auto build = [&] {
    auto atlas = std::make_unique<SelfMotionAtlas>(arm.chain, arm.space, TraceOptions{});
    for (const auto& [x, requests] : points) atlas->add_point(x, {requests[2]});  // the middle one seeds
    return atlas;
  };
  const auto forward = build(), backward = build(), threaded = build();
  std::vector<std::vector<std::optional<SelfMotionPath>>> a(points.size()), b(points.size()), t(points.size());
  for (size_t i = 0; i < points.size(); ++i)
    for (const auto& q : points[i].second) a[i].push_back(forward->path_through(points[i].first, q));
  for (size_t i = points.size(); i-- > 0;) {
    b[i].resize(points[i].second.size());
    for (size_t j = points[i].second.size(); j-- > 0;) b[i][j] = backward->path_through(points[i].first, points[i].second[j]);
  }
  {
    for (auto& v : t) v.resize(5);
    std::vector<std::jthread> pool;
    for (int half = 0; half < 2; ++half)
      pool.emplace_back([&, half] {
        for (size_t i = 0; i < points.size(); ++i)
          for (size_t j = static_cast<size_t>(half); j < points[i].second.size(); j += 2)
            t[i][j] = threaded->path_through(points[i].first, points[i].second[j]);
      });
  }
  for (size_t i = 0; i < points.size(); ++i)
    for (size_t j = 0; j < points[i].second.size(); ++j) {
      ASSERT_TRUE(a[i][j] && b[i][j] && t[i][j]);
      EXPECT_TRUE(same_bits(*a[i][j], *b[i][j])) << "point " << i << ", request " << j;
      EXPECT_TRUE(same_bits(*a[i][j], *t[i][j])) << "point " << i << ", request " << j;
    }
  EXPECT_EQ(threaded->counts().traced, forward->counts().traced);
}

// A request with its angles whole turns away gets the same component with its angles moved by those
// turns: the path through the request itself, not through its copy modulo 2 pi.
TEST(SelfMotionAtlas, ARequestWholeTurnsAwayGetsItsOwnTurns) {
  std::mt19937 rng(11);
  const Arm arm = chapter3();
  const auto [q0, x] = random_start(arm, rng);
  const auto requests = along(arm, x, q0, 3);
  ASSERT_EQ(requests.size(), 3u);
  SelfMotionAtlas atlas(arm.chain, arm.space, TraceOptions{});
  atlas.add_point(x, {requests[0]});
  JointVector turned = requests[1];
  turned[0] += 2.0 * kPi;
  turned[2] -= 4.0 * kPi;
  const auto plain = atlas.path_through(x, requests[1]), moved = atlas.path_through(x, turned);
  ASSERT_TRUE(plain && moved);
  EXPECT_LT((moved->configuration(0.0) - turned).norm(), 1e-6);
  // the same path moved by the turns (their projections differ by rounding, the angles 4 pi apart:
  // measured 5.7e-12)
  EXPECT_LT((moved->configuration(0.7) - plain->configuration(0.7) - (turned - requests[1])).norm(), 1e-9);
  EXPECT_EQ(atlas.counts().traced, 1);
}

// At a coregular task point the manifold's branches meet at a singular configuration, where the
// traces of both end: a request next to it (1e-5 and 1e-3 along either branch, and on it) lies within
// kOnPath of both, and gets the nearer, whatever the order of the requests (the components are all
// traced at the first request, from the seeds in their order).
TEST(SelfMotionAtlas, NextToABifurcationPointTheNearerBranchWinsInAnyOrder) {
  const Arm arm = chapter3();
  JointVector qs(3);
  qs << 0.3, 0.0, kPi;  // links 1 and 2 aligned, link 3 folded back: |x| = 0.4 + 1/3 - 4/15 = 7/15, a d3 crossing
  TaskVector x;
  rikc::forward_map(arm.chain, arm.space, qs, x);
  // points on the branches: configurations near qs corrected onto x, traced whole, one per branch
  SelfMotionTracer tracer(arm.chain, arm.space, TraceOptions{});
  std::vector<SelfMotionPath> branches;
  std::mt19937 rng(5);
  for (int i = 0; i < 40 && branches.size() < 4; ++i) {
    JointVector q = qs;
    for (int j = 0; j < 3; ++j) q[j] += std::uniform_real_distribution<double>(-0.3, 0.3)(rng);
    if (!tracer.correct(x, q) || (q - qs).norm() < 1e-2) continue;
    if (std::any_of(branches.begin(), branches.end(), [&](const SelfMotionPath& b) { return b.project(q).distance < 1e-6; })) continue;
    if (auto t = tracer.try_trace(x, q); t.path && !t.path->closed()) branches.push_back(std::move(*t.path));
  }
  ASSERT_GE(branches.size(), 2u) << "no two branches through the singular configuration";
  std::vector<JointVector> seeds, requests{qs};
  for (const auto& b : branches) {
    seeds.push_back(b.configuration(b.lower_bound() + 0.5 * b.length()));
    for (const double d : {1e-5, 1e-3})
      for (const double psi : {b.lower_bound() + d, b.upper_bound() - d}) {
        JointVector q = b.configuration(psi);
        if (tracer.correct(x, q)) requests.push_back(q);
      }
  }
  SelfMotionAtlas forward(arm.chain, arm.space, TraceOptions{}), backward(arm.chain, arm.space, TraceOptions{});
  forward.add_point(x, seeds);
  backward.add_point(x, seeds);
  std::vector<std::optional<SelfMotionPath>> a, b(requests.size());
  for (const auto& q : requests) a.push_back(forward.path_through(x, q));
  for (size_t j = requests.size(); j-- > 0;) b[j] = backward.path_through(x, requests[j]);
  for (size_t j = 0; j < requests.size(); ++j) {
    ASSERT_EQ(a[j].has_value(), b[j].has_value()) << "request " << j;
    if (a[j]) {
      EXPECT_TRUE(same_bits(*a[j], *b[j])) << "request " << j;
    }
  }
  EXPECT_EQ(forward.counts().traced, static_cast<long>(branches.size()));
  RecordProperty("branches", static_cast<int>(branches.size()));
}

// A request on a component no seed lies on is traced from itself each time (counted, not kept); a
// task point that is none of the atlas's gets nothing, one within 1e-9 of a point is that point.
TEST(SelfMotionAtlas, UnseededComponentsAreTracedFromTheRequestAndUnknownPointsGetNothing) {
  std::mt19937 rng(3);
  const Arm arm = chapter3();
  const auto [q0, x] = random_start(arm, rng);
  SelfMotionAtlas atlas(arm.chain, arm.space, TraceOptions{});
  atlas.add_point(x, {});
  for (int i = 0; i < 2; ++i) {
    const auto p = atlas.path_through(x, q0);
    ASSERT_TRUE(p);
    EXPECT_LT((p->configuration(0.0) - q0).norm(), 1e-9);  // a trace from the request itself starts there
  }
  EXPECT_EQ(atlas.counts().unseeded, 2);
  EXPECT_EQ(atlas.counts().traced, 0);
  TaskVector near = x, far = x;
  near[0] += 1e-12;
  far[0] += 1e-3;
  EXPECT_TRUE(atlas.path_through(near, q0));
  EXPECT_FALSE(atlas.path_through(far, q0));
  EXPECT_THROW(atlas.add_point(TaskVector::Zero(3), {}), InvalidInput);
}

}  // namespace
}  // namespace bb::selfmotion
