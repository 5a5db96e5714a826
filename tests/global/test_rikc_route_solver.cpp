// The Ch. 4 route solve (global/rikc_route_solver) and the routes it is built on: every route of
// the bb-roadmap listed once and seeded with a joint path that realises the task inside the
// limits, and the DP seed of Step 5 the cheapest on its grid; on the gamma = 2 crank (Sec. 4.6)
// the periodic solve is certified at 7.9077 (the thesis's 7.90), on gamma = 10 at 32.2328 (32.23),
// on gamma = 3 and a crank with its symmetry broken,
// on both elbows (the task's mirror symmetry), every bound holds, and the result does not depend
// on the thread count; bad options are refused by name.
#include <gtest/gtest.h>
#include <Eigen/SVD>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <tuple>

#include "arms/planar_3r_vsa/rikc_coregular_values.hpp"
#include "arms/planar_3r_vsa/rikc_joint_limit_bifurcations.hpp"
#include "arms/planar_3r_vsa/rikc_routes.hpp"
#include "core/error.hpp"
#include "global/rikc_route_solver.hpp"
#include "global/rikc_step_cost.hpp"
#include "common/random_crank.hpp"
#include "io/config.hpp"
#include "rikc/forward_map.hpp"

namespace bb::global {
namespace {

constexpr double kPi = std::numbers::pi;

io::Config crank2() { return io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/ch4_crank_gamma2.yaml"); }

// the same crank with another aspect ratio gamma (a config value: nothing else changes)
io::Config crank_with_aspect_ratio(double gamma) {
  auto y = YAML::LoadFile(std::string(BBPLAN_SOURCE_DIR) + "/experiments/ch4_crank_gamma2.yaml");
  y["task"]["compliance"]["aspect_ratio"] = gamma;
  return io::parse_config(y, "crank gamma " + std::to_string(gamma));
}

using testing::random_crank;

// The DP seed (rikc_route_dp.hpp) of a cyclic route: on the task at every sample, inside the
// limits, a sample at every node time, no 2 pi jumps, closed (the end the start plus whole turns);
// and its cost the least on its grid against every change of one sample (the step cost written
// out here: positions linear, compliances log-linear, W at the middle), which a wrong
// predecessor, a wrong step cost or a missed grid point breaks.
double dp_step(const io::Config& c, const JointVector& qa, const JointVector& qb, double dt) {
  JointVector qm(6), qd(6);
  for (int i = 0; i < 6; ++i) {
    const double delta = i < 3 ? std::remainder(qb[i] - qa[i], 2 * kPi) : std::log(qb[i] / qa[i]);
    qm[i] = i < 3 ? qa[i] + 0.5 * delta : std::sqrt(qa[i] * qb[i]);
    qd[i] = (i < 3 ? delta : qm[i] * delta) / dt;
  }
  JointMatrix W;
  rikc::weighting_matrix(*c.chain, rikc::Criterion::kActuatorVelocity, qm, W);
  return 0.5 * qd.dot(W * qd) * dt;
}

// no interior sample of a DP path can be swapped for another grid point of its slice (within
// max_psi_step of both neighbours) at a lower cost
void expect_cheapest_on_grid(const io::Config& c, const arms::RikcSelfMotionManifolds& m, const arms::RikcRoadmap& roadmap,
                             const arms::RikcRoute& route, const std::vector<instant::PathSample>& path, const RikcRouteDpOptions& o) {
  for (size_t j = 1; j + 1 < path.size(); ++j) {
    arms::RikcFeasibleInterval iv;
    ASSERT_TRUE(arms::rikc_route_feasible_interval(m, *c.task, roadmap, route, path[j].t, iv));
    TaskVector x;
    c.task->evaluate(path[j].t, x);
    const double dt0 = path[j].t - path[j - 1].t, dt1 = path[j + 1].t - path[j].t;
    const double here = dp_step(c, path[j - 1].q, path[j].q, dt0) + dp_step(c, path[j].q, path[j + 1].q, dt1);
    const double turn = 2 * kPi * std::floor((iv.psi_lower + kPi) / (2 * kPi));
    for (double k = std::floor((iv.psi_lower - turn) / o.psi_step) + 1.0; turn + k * o.psi_step < iv.psi_upper; k += 1.0) {
      JointVector q(6);
      ASSERT_TRUE(m.configuration(x, iv.elbow, turn + k * o.psi_step, q));
      const auto psi_of = [](const JointVector& v) { return v[0] + v[1] + v[2]; };
      if (std::abs(std::remainder(psi_of(q) - psi_of(path[j - 1].q), 2 * kPi)) > o.max_psi_step ||
          std::abs(std::remainder(psi_of(path[j + 1].q) - psi_of(q), 2 * kPi)) > o.max_psi_step)
        continue;
      const double there = dp_step(c, path[j - 1].q, q, dt0) + dp_step(c, q, path[j + 1].q, dt1);
      EXPECT_GE(there, here * (1.0 - 1e-12)) << "t = " << path[j].t << ", psi " << turn + k * o.psi_step;
    }
  }
}

void expect_dp_seed(const io::Config& c, const arms::RikcSelfMotionManifolds& m, const arms::RikcRoadmap& roadmap,
                    const arms::RikcRoute& route, const std::vector<double>& events, const std::vector<double>& nodes) {
  RikcRouteDpOptions o;
  o.slices = 60;
  o.psi_step = 0.1;
  const auto dp = rikc_route_dp_seed(m, *c.task, roadmap, route, rikc::Criterion::kActuatorVelocity, true, events, nodes, o);
  ASSERT_TRUE(dp.found);
  const auto& path = dp.path;
  ASSERT_GE(path.size(), 61u);
  EXPECT_EQ(path.front().t, 0.0);
  EXPECT_EQ(path.back().t, 1.0);
  double worst = 0.0, jump = 0.0, total = 0.0;
  for (size_t k = 0; k + 1 < path.size(); ++k) {
    TaskVector x, f, e;
    c.task->evaluate(path[k].t, x);
    rikc::forward_map(*c.chain, c.task->space(), path[k].q, f);
    rikc::task_difference(c.task->space(), f, x, e);
    worst = std::max(worst, e.norm());
    EXPECT_TRUE(m.within_limits(path[k].q)) << "t = " << path[k].t;
    EXPECT_GT(path[k + 1].t, path[k].t);
    jump = std::max(jump, (path[k + 1].q.head(3) - path[k].q.head(3)).cwiseAbs().maxCoeff());
    total += dp_step(c, path[k].q, path[k + 1].q, path[k + 1].t - path[k].t);
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(jump, kPi);  // the angles continued
  for (const double t : nodes)
    EXPECT_TRUE(std::any_of(path.begin(), path.end(), [&](const auto& s) { return std::abs(s.t - t) < 1e-9; })) << "node " << t;
  const JointVector d = path.back().q - path.front().q;
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(d[i], i < 3 ? 2 * kPi * std::round(d[i] / (2 * kPi)) : 0.0, 1e-12);
  EXPECT_NEAR(dp.cost, total, 1e-9 * total);  // the reported cost is the path's
  // rikc_path_cost (the bound repair's cost of a piece) is the same sum, and additive at any time
  // (a step cut in two pays its shares: the rate is constant on a step)
  const auto cost_of = [&](double from, double to) { return rikc_path_cost(*c.chain, rikc::Criterion::kActuatorVelocity, path, from, to); };
  EXPECT_NEAR(cost_of(0.0, 1.0), total, 1e-12 * total);
  const double cut = 0.5 * (path[10].t + path[11].t);
  EXPECT_NEAR(cost_of(0.0, cut) + cost_of(cut, 1.0), total, 1e-12 * total);
  EXPECT_EQ(cost_of(0.3, 0.3), 0.0);
  expect_cheapest_on_grid(c, m, roadmap, route, path, o);
  // the DP on a piece (a sub-task or window bound's seed): free ends at its ends, on the task,
  // inside the limits, a sample at every node inside, the reported cost its own, and without the
  // node times the cheapest on its grid
  std::vector<double> inside;
  for (const double t : nodes)
    if (t > 0.2 && t < 0.45) inside.push_back(t);
  const auto piece = rikc_route_dp_piece(m, *c.task, roadmap, route, rikc::Criterion::kActuatorVelocity, 0.2, 0.45, 10, events, inside, o);
  ASSERT_TRUE(piece.found);
  EXPECT_EQ(piece.path.front().t, 0.2);
  EXPECT_EQ(piece.path.back().t, 0.45);
  EXPECT_GE(piece.path.size(), 16u);  // ceil(60 x 0.25) slices at least
  double piece_total = 0.0;
  for (size_t k = 0; k < piece.path.size(); ++k) {
    TaskVector x, f, e;
    c.task->evaluate(piece.path[k].t, x);
    rikc::forward_map(*c.chain, c.task->space(), piece.path[k].q, f);
    rikc::task_difference(c.task->space(), f, x, e);
    EXPECT_LT(e.norm(), 1e-9);
    EXPECT_TRUE(m.within_limits(piece.path[k].q));
    if (k + 1 < piece.path.size()) piece_total += dp_step(c, piece.path[k].q, piece.path[k + 1].q, piece.path[k + 1].t - piece.path[k].t);
  }
  for (const double t : inside)
    EXPECT_TRUE(std::any_of(piece.path.begin(), piece.path.end(), [&](const auto& x) { return std::abs(x.t - t) < 1e-9; })) << "node " << t;
  EXPECT_NEAR(piece.cost, piece_total, 1e-9 * std::max(1.0, piece_total));
  // (the node times are interpolated between the slices, which the DP optimised: the slices alone
  // are the cheapest on the grid)
  const auto slices = rikc_route_dp_piece(m, *c.task, roadmap, route, rikc::Criterion::kActuatorVelocity, 0.2, 0.45, 10, events, {}, o);
  ASSERT_TRUE(slices.found);
  EXPECT_LE(slices.path.size(), piece.path.size());
  expect_cheapest_on_grid(c, m, roadmap, route, slices.path, o);
}

// Every route once (the roadmap's own count), each seed a joint path on the task (closed-form
// configurations: task error at rounding), inside the limits, continuous in its angles, and the
// cyclic ones closed.
void expect_routes_and_seeds(const io::Config& c) {
  const arms::RikcSelfMotionManifolds m(*c.chain);
  const auto values = arms::rikc_coregular_values(m, *c.task);
  const auto limits = arms::rikc_joint_limit_bifurcations(m, *c.task, values);
  const auto roadmap = arms::rikc_roadmap(m, *c.task, values, limits);
  const auto all = arms::rikc_routes(roadmap, false, 100000), cyclic = arms::rikc_routes(roadmap, true, 100000);
  ASSERT_TRUE(all.complete);
  EXPECT_EQ(static_cast<double>(all.routes.size()), roadmap.total);
  EXPECT_EQ(static_cast<double>(cyclic.routes.size()), roadmap.cyclic);
  ASSERT_GT(cyclic.routes.size(), 0u);
  const auto events = arms::rikc_event_times(roadmap);
  const auto nodes = rikc_node_times(events, 25, 1e-3);
  for (const auto& route : cyclic.routes) {
    SCOPED_TRACE(route.text);
    ASSERT_TRUE(route.cyclic);
    const auto seed = arms::rikc_route_seed(m, *c.task, roadmap, route, true, nodes);
    ASSERT_GE(seed.size(), 2u);
    EXPECT_EQ(seed.front().t, 0.0);
    EXPECT_EQ(seed.back().t, 1.0);
    double worst = 0.0, jump = 0.0;
    for (size_t k = 0; k < seed.size(); ++k) {
      const auto& s = seed[k];
      if (k + 1 < seed.size()) {  // the end is the start plus whole turns: checked below
        TaskVector x, f, e;
        c.task->evaluate(s.t, x);
        rikc::forward_map(*c.chain, c.task->space(), s.q, f);
        rikc::task_difference(c.task->space(), f, x, e);
        worst = std::max(worst, e.norm());
        EXPECT_TRUE(m.within_limits(s.q)) << "t = " << s.t;
      }
      if (k > 0) {
        EXPECT_GT(s.t, seed[k - 1].t);
        // (across an event the seed goes from the middle of one feasible path to the middle of
        // the next: the joint path passes the apex or the singular point between them)
        const bool across_event = std::any_of(events.begin(), events.end(), [&](double e) { return e >= seed[k - 1].t - 1e-9 && e <= s.t + 1e-9; });
        if (!across_event) jump = std::max(jump, (s.q.head(3) - seed[k - 1].q.head(3)).cwiseAbs().maxCoeff());
      }
    }
    EXPECT_LT(worst, 1e-9);  // closed form: the task error is rounding
    EXPECT_LT(jump, 0.5);    // no 2 pi jumps, no jump to another feasible path between the events
    const JointVector d = seed.back().q - seed.front().q;
    for (int i = 0; i < 6; ++i)
      EXPECT_NEAR(d[i], i < 3 ? 2 * kPi * std::round(d[i] / (2 * kPi)) : 0.0, 1e-12);
    expect_dp_seed(c, m, roadmap, route, events, nodes);
  }
}

TEST(RikcRoutes, EveryRouteOnceAndItsSeedRealisesTheTaskOnTheCrank) { expect_routes_and_seeds(crank2()); }

TEST(RikcRoutes, EveryRouteOnceAndItsSeedRealisesTheTaskOnRandomCranks) {
  std::mt19937 rng(23);
  for (int trial = 0; trial < 2; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_routes_and_seeds(random_crank(rng));
  }
}

// A piece's DP (the seed of a sub-task or window bound) finds the cheap path that runs in a
// valley along its feasible path's bound: on the gamma = 8 crank, window [0.675, 0.696] of route
// S3 C8 B5 C10 C11 L8 B14 C27 L21 T3, the class's cheapest path found by a complete deformation
// pays 0.80 there at 0.97-0.9996 of its feasible path, where q_c is steep in psi (a twist
// alignment is near); the psi grid alone gives 4.51 (4.53 deformed: the window bound that culled
// the gamma = 8 optimum, session 15). With the points near both bounds the grid path costs 2.38,
// in the valley (deformed: 0.635, and the window bound no longer culls the optimum).
TEST(RikcRouteDp, APieceFindsTheValleyAlongItsFeasiblePathsBound) {
  const auto c = crank_with_aspect_ratio(8.0);
  const arms::RikcSelfMotionManifolds m(*c.chain);
  const auto values = arms::rikc_coregular_values(m, *c.task);
  const auto limits = arms::rikc_joint_limit_bifurcations(m, *c.task, values);
  const auto roadmap = arms::rikc_roadmap(m, *c.task, values, limits);
  const auto routes = arms::rikc_routes(roadmap, true, 100000);
  const auto it = std::find_if(routes.routes.begin(), routes.routes.end(), [](const auto& r) { return r.text == "S3 C8 B5 C10 C11 L8 B14 C27 L21 T3"; });
  ASSERT_NE(it, routes.routes.end());
  const auto events = arms::rikc_event_times(roadmap);
  const auto piece = rikc_route_dp_piece(m, *c.task, roadmap, *it, rikc::Criterion::kActuatorVelocity, 0.675019, 0.695685, 2, events, {});
  ASSERT_TRUE(piece.found);
  EXPECT_LT(piece.cost, 3.0);
  // in the valley: its last sample in the top 3% of its feasible path
  arms::RikcFeasibleInterval iv;
  ASSERT_TRUE(arms::rikc_route_feasible_interval(m, *c.task, roadmap, *it, piece.path.back().t, iv));
  const double psi = piece.path.back().q.head(3).sum();
  const double f = (psi + 2 * kPi * std::round((0.5 * (iv.psi_lower + iv.psi_upper) - psi) / (2 * kPi)) - iv.psi_lower) / (iv.psi_upper - iv.psi_lower);
  EXPECT_GT(f, 0.97) << "psi " << psi << " in [" << iv.psi_lower << ", " << iv.psi_upper << "]";
}

// both elbow poses have an optimum, and the two are equal (the task's mirror symmetry; the
// deformations to Ipopt's tolerance)
void expect_equal_elbows(const RikcSolveResult& r) {
  ASSERT_GE(r.best_by_elbow[0], 0);
  ASSERT_GE(r.best_by_elbow[1], 0);
  const double up = r.routes[static_cast<size_t>(r.best_by_elbow[0])].cost, down = r.routes[static_cast<size_t>(r.best_by_elbow[1])].cost;
  EXPECT_NEAR(up, down, 1e-6 * up);
}

TEST(RikcRouteSolve, NodeTimesPutANodeInEveryGapWiderThanTheMinimum) {
  const std::vector<double> events{0.0, 0.1, 0.1005, 0.37, 0.9, 1.0};
  const auto t = rikc_node_times(events, 11, 1e-3);
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_EQ(t.back(), 1.0);
  for (size_t k = 1; k < t.size(); ++k) EXPECT_GT(t[k], t[k - 1]);
  for (size_t k = 0; k + 1 < events.size(); ++k) {
    const int inside = static_cast<int>(std::count_if(t.begin(), t.end(), [&](double v) { return v > events[k] && v < events[k + 1]; }));
    if (events[k + 1] - events[k] > 1e-3)
      EXPECT_GE(inside, 1) << events[k];
    else
      EXPECT_EQ(inside, 0) << events[k];
  }
  EXPECT_THROW((void)rikc_node_times(events, 1, 1e-3), InvalidInput);
  RikcRouteDpOptions dp;
  dp.psi_step = 0.0;
  EXPECT_THROW(dp.validate(), InvalidInput);
  dp = {};
  dp.max_psi_step = 0.01;  // below psi_step
  EXPECT_THROW(dp.validate(), InvalidInput);
  dp = {};
  dp.event_offsets = {0.5};
  EXPECT_THROW(dp.validate(), InvalidInput);
}

// Sec. 4.6: the gamma = 2 crank's optimal cycle costs 7.90 (the thesis, to two decimals); the
// solve certifies it on both elbow poses, whose optima are equal (the task is its own mirror image
// about the x axis with t -> -t, which swaps the elbows); every route's optimum is above its bound.
// The optimum converged in the nodes is 7.9077 (task error threshold 1e-13: 105 nodes, 7.907716
// with the log compliance spline, 7.907748 with the linear one); at the default threshold 1e-9 the
// log spline stops at 53 nodes with 7.90682 (the linear one at 27 with 7.90435: its spline leaves
// the task between the nodes and cuts the corner). So the value is checked against 7.9077 to 2e-3
// (the discretisation at the default threshold, 9e-4 measured), and the thesis's 7.90 within 0.01
// (docs/reproduction.md: its deformation's own discretisation).
TEST(RikcRouteSolve, TheGamma2CrankIsCertifiedAtTheThesisOptimumOnBothElbows) {
  const auto c = crank2();
  RikcSolveOptions o;
  o.deform = c.deform;
  o.bound_window = 1;  // the thesis's sub-task bounds (the window bounds: WindowBoundsOnTheCrank...)
  const auto r = rikc_solve(*c.chain, *c.task, o);
  EXPECT_TRUE(r.certified);
  EXPECT_TRUE(r.roadmap_inconsistencies.empty());
  EXPECT_EQ(r.routes.size(), 10u);  // 5 cyclic per elbow (Table 4.1)
  EXPECT_NEAR(r.best_cost, 7.9077, 2e-3);
  EXPECT_NEAR(r.best_cost, 7.90, 0.01);
  ASSERT_GE(r.best_by_elbow[0], 0);
  ASSERT_GE(r.best_by_elbow[1], 0);
  const double up = r.routes[static_cast<size_t>(r.best_by_elbow[0])].cost, down = r.routes[static_cast<size_t>(r.best_by_elbow[1])].cost;
  EXPECT_NEAR(up, down, 1e-6 * up);  // the mirror image (deformations to Ipopt's tolerance)
  EXPECT_EQ(r.bound_violations, 0);
  EXPECT_EQ(r.subtask_failures, 0);
  EXPECT_LT(r.promising, 10);  // the bounds cull
  // the bound repair fires here (measured 4: the sub-task optimum on [0.628, 0.646], 0.2207, is a
  // local optimum above its class's minimum: the route S2 B10 B14 T2's optimum pays 0.1407 there)
  // and the certificate stands; the routes come in increasing repaired bound
  EXPECT_GT(r.bound_repairs, 0);
  EXPECT_EQ(r.repaired_routes, 0);
  for (size_t i = 1; i < r.routes.size(); ++i) EXPECT_LE(r.routes[i - 1].lower_bound, r.routes[i].lower_bound);
  // a witness's cost on its dense mesh (rikc_path_cost) is its optimum's to well within the
  // repair's tolerance of 1e-3 (the mesh's sum against the spline's quadrature)
  const auto& best = r.routes[static_cast<size_t>(r.best)];
  const double mesh = rikc_path_cost(*c.chain, o.deform.criterion, best.path, 0.0, 1.0);
  EXPECT_NEAR(mesh, best.cost, 1e-4 * best.cost) << "mesh " << mesh;
  for (const auto& x : r.routes) {
    if (!x.deformed) {
      EXPECT_GE(x.lower_bound, r.best_cost) << x.route;
      continue;
    }
    EXPECT_TRUE(x.converged) << x.route << ": " << x.message;
    EXPECT_LE(x.lower_bound, x.cost) << x.route;
    EXPECT_EQ(x.turns, (std::array<int, 3>{0, 0, 0})) << x.route;  // the crank circles outside the base
  }
}

// gamma is a config value: another aspect ratio of the same crank is solved and certified without
// retuning, with equal optima on both elbows (the mirror symmetry)
TEST(RikcRouteSolve, AnotherAspectRatioIsCertifiedWithEqualElbows) {
  const auto c = crank_with_aspect_ratio(1.5);
  RikcSolveOptions o;
  o.deform = c.deform;
  const auto r = rikc_solve(*c.chain, *c.task, o);
  EXPECT_TRUE(r.certified);
  EXPECT_EQ(r.bound_violations, 0);
  ASSERT_GE(r.best_by_elbow[0], 0);
  ASSERT_GE(r.best_by_elbow[1], 0);
  const double up = r.routes[static_cast<size_t>(r.best_by_elbow[0])].cost, down = r.routes[static_cast<size_t>(r.best_by_elbow[1])].cost;
  EXPECT_NEAR(up, down, 1e-6 * up);
  EXPECT_LT(r.best_cost, 7.90);  // a rounder compliance turns with less compliance motion (5.927 measured)
}

// The experimental window bounds (bound_window 3) on the gamma = 2 crank: every route's bound at
// least its sub-task bound, the certified optimum unchanged (7.90682 measured with and without),
// one class per elbow left promising (the thesis's count after its culling, Sec. 4.6; the sub-task
// bounds alone leave 4), and, deforming every class, no route whose deformed optimum lies below
// its bound (measured: 7.7279 <= 7.9068 ... 54.13 <= 71.003). And every deformed route passes the
// class check (on its feasible path at each sub-task's middle): a slipped path is not reported as
// the route's optimum.
TEST(RikcRouteSolve, WindowBoundsOnTheCrankLeaveOneClassPerElbowAndHoldOnEveryClass) {
  const auto c = crank2();
  RikcSolveOptions o;
  o.deform = c.deform;
  o.bound_window = 3;
  o.cull = false;  // every class deformed; the culled solve's promising routes are those below the best
  const auto all = rikc_solve(*c.chain, *c.task, o);
  EXPECT_TRUE(all.certified);
  EXPECT_NEAR(all.best_cost, 7.90682, 1e-4);
  EXPECT_GT(all.window_bounds, 0);
  EXPECT_EQ(all.bound_violations, 0);
  EXPECT_EQ(all.left_class, 0);
  long promising = 0;
  for (const auto& x : all.routes) {
    EXPECT_GE(x.lower_bound, x.subtask_bound) << x.route;
    if (x.lower_bound < all.best_cost) ++promising;
    ASSERT_TRUE(x.deformed) << x.route;
    if (x.converged && x.stayed_in_class) {
      EXPECT_GE(x.cost, x.lower_bound) << x.route;
    }
  }
  EXPECT_EQ(promising, 2);
}

// gamma = 3, which the solve could not certify while its deformations ran in the sparse form alone
// (150 s budget, 5 of 8 routes at Ipopt's iteration limit): the sparse form's regularised steps
// crawl on routes through the singularity branches, and the automatic form continues them dense
// (ipopt_deformation.hpp). 17.1027 measured on both elbows; 2e-3 as for gamma = 2 (the
// discretisation at the default task error threshold).
TEST(RikcRouteSolve, TheGamma3CrankIsCertifiedWithEqualElbows) {
  const auto c = crank_with_aspect_ratio(3);
  RikcSolveOptions o;
  o.deform = c.deform;
  const auto r = rikc_solve(*c.chain, *c.task, o);
  EXPECT_TRUE(r.certified) << "gap " << r.gap;
  EXPECT_EQ(r.bound_violations, 0);
  EXPECT_EQ(r.not_converged, 0);
  EXPECT_NEAR(r.best_cost, 17.1027, 2e-3);
  ASSERT_GE(r.best_by_elbow[0], 0);
  ASSERT_GE(r.best_by_elbow[1], 0);
  const double up = r.routes[static_cast<size_t>(r.best_by_elbow[0])].cost, down = r.routes[static_cast<size_t>(r.best_by_elbow[1])].cost;
  EXPECT_NEAR(up, down, 1e-6 * up);
}

// Sec. 4.6, gamma = 10 (experiments/ch4_crank_gamma10.yaml): 30 cyclic routes per elbow (Table
// 4.1), the bounds cull all but a few, and the certified optimum is the thesis's 32.23 (32.2328
// measured, both elbows; 2e-3 as for gamma = 2), the distal link turning once (its winding).
TEST(RikcRouteSolve, TheGamma10CrankIsCertifiedAtTheThesisOptimum) {
  const auto c = io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/ch4_crank_gamma10.yaml");
  RikcSolveOptions o;
  o.deform = c.deform;
  const auto r = rikc_solve(*c.chain, *c.task, o);
  EXPECT_TRUE(r.certified) << "gap " << r.gap;
  EXPECT_EQ(r.bound_violations, 0);
  EXPECT_EQ(r.routes.size(), 60u);
  EXPECT_EQ(std::count_if(r.routes.begin(), r.routes.end(), [](const auto& x) { return x.elbow == arms::Elbow::kUp; }), 30);
  EXPECT_LT(r.promising, 15);
  EXPECT_NEAR(r.best_cost, 32.2328, 2e-3);
  EXPECT_NEAR(r.best_cost, 32.23, 0.01);
  expect_equal_elbows(r);
  EXPECT_EQ(r.routes[static_cast<size_t>(r.best)].turns, (std::array<int, 3>{0, 0, 1}));
}

// A crank of my own whose compliance axis is 8e-4 rad off tangential (the mirror symmetry broken a
// little): route S4 B2 B6 T4 stopped at Ipopt's iteration limit from both seeds in the sparse form
// (gap 0.354, uncertified), its near-mirror S2 B10 B14 T2 converged to 7.2428. Every deformed route
// must converge, and the two near-mirror routes agree to 1e-3 relative (the asymmetry's size).
TEST(RikcRouteSolve, ACrankWithItsSymmetryBrokenIsCertified) {
  const auto c = io::parse_config(YAML::Load(R"(
robot: {links: [0.46, 0.43, 0.11], vsa: {c0: 0.001, xi: 5.86, compliance_limits: [0.001, 10]}}
task:
  space: particle_planar
  motion: {type: circle, center: [0.2, 0.35], radius: 0.12, phase: 1.05}
  compliance: {type: eigen, lambda2: 0.1, aspect_ratio: 1.8, angle: {linear: [2.62, 2.62+2*pi]}}
planner: {criterion: actuator}
deform: {boundary: periodic, nodes: 25, arc_half_width: 0.5}
)"), "asymmetric crank");
  RikcSolveOptions o;
  o.deform = c.deform;
  o.bound_window = 1;  // (the window bounds cull one of the two near-mirror routes)
  const auto r = rikc_solve(*c.chain, *c.task, o);
  EXPECT_TRUE(r.certified) << "gap " << r.gap;
  EXPECT_NEAR(r.best_cost, 3.5827, 2e-3);
  std::map<std::string, double> cost;
  for (const auto& x : r.routes) {
    if (!x.deformed) continue;
    EXPECT_TRUE(x.converged) << x.route << ": " << x.message;
    cost[x.route] = x.cost;
  }
  ASSERT_TRUE(cost.count("S4 B2 B6 T4") && cost.count("S2 B10 B14 T2"));
  EXPECT_NEAR(cost["S4 B2 B6 T4"], cost["S2 B10 B14 T2"], 1e-3 * cost["S2 B10 B14 T2"]);
}

// Fixed ends (3.2) on the Ch. 4 roadmap: only the routes whose end feasible paths hold the fixed
// configurations, seeds that start and end at them. Fixed at the free-end optimum's own ends, the
// optimum must be the free one (it is feasible, and the free problem relaxes the fixed one), on a
// fraction of the routes; fixed elsewhere (the thesis's start at both ends) it can only cost more.
// 1e-5 relative: both deform the same class to Ipopt's tolerance from different seeds (7.906659 and
// 7.906659 measured).
TEST(RikcRouteSolve, FixedEndsAtTheFreeOptimumsEndsGiveTheFreeOptimum) {
  auto c = crank2();
  RikcSolveOptions o;
  o.deform = c.deform;
  o.deform.boundary = deform::PathBoundary::kFree;
  const auto free = rikc_solve(*c.chain, *c.task, o);
  ASSERT_TRUE(free.certified);
  ASSERT_GE(free.best, 0);
  const auto& path = free.routes[static_cast<size_t>(free.best)].path;
  RikcSolveOptions f = o;
  f.deform.boundary = deform::PathBoundary::kFixed;
  f.ends.start = path.front().q;
  f.ends.end = path.back().q;
  const auto fixed = rikc_solve(*c.chain, *c.task, f);
  EXPECT_TRUE(fixed.certified);
  EXPECT_LT(fixed.routes.size(), free.routes.size());
  EXPECT_NEAR(fixed.best_cost, free.best_cost, 1e-5 * free.best_cost);
  ASSERT_GE(fixed.best, 0);
  const auto& held = fixed.routes[static_cast<size_t>(fixed.best)].path;
  // held where given, but for the projection onto the task of a given end off it by e (the free
  // optimum's end: a traced sample, on the task to the tracer's Newton tolerance): a Newton step of
  // |e| / sigma_min(J), taken 10 times for the second-order terms and the weighted step (measured
  // at t = 1: e = 1.4e-11, sigma_min(J) = 0.0275, held 1.1e-9 from the given end, 2.2 |e| / sigma_min)
  for (const auto& [h, g, t] : {std::tuple{held.front().q, path.front().q, 0.0}, std::tuple{held.back().q, path.back().q, 1.0}}) {
    TaskVector x, fx;
    TaskJacobian J;
    c.task->evaluate(t, x);
    rikc::forward_map(*c.chain, c.task->space(), g, fx, &J);
    const double sigma_min = Eigen::JacobiSVD<TaskJacobian>(J).singularValues().minCoeff();
    EXPECT_LT((h - g).norm(), 1e-12 + 10.0 * (fx - x).norm() / sigma_min) << "t = " << t;
  }
  // both ends at the thesis's start configuration (projected onto the task by make_problem)
  c.deform.boundary = deform::PathBoundary::kFixed;
  c.end = c.start;
  const auto problem = io::make_problem(c);
  f.ends = problem.ends();
  const auto start = rikc_solve(*c.chain, *c.task, f);
  EXPECT_TRUE(start.certified);
  EXPECT_GE(start.best_cost, free.best_cost - 1e-5 * free.best_cost);
  ASSERT_GE(start.best, 0);
  const auto& s = start.routes[static_cast<size_t>(start.best)].path;
  EXPECT_LT((s.front().q - *f.ends.start).norm(), 1e-9);
  EXPECT_LT((s.back().q - *f.ends.end).norm(), 1e-9);
}

TEST(RikcRouteSolve, ItsResultDoesNotDependOnTheThreadCount) {
  const auto c = crank2();
  RikcSolveOptions o;
  o.deform = c.deform;
  o.threads = 1;
  const auto one = rikc_solve(*c.chain, *c.task, o);
  o.threads = 2;
  const auto two = rikc_solve(*c.chain, *c.task, o);
  EXPECT_EQ(one.best_cost, two.best_cost);
  EXPECT_EQ(one.promising, two.promising);
  ASSERT_EQ(one.routes.size(), two.routes.size());
  for (size_t i = 0; i < one.routes.size(); ++i) {
    EXPECT_EQ(one.routes[i].route, two.routes[i].route);
    EXPECT_EQ(one.routes[i].lower_bound, two.routes[i].lower_bound);
    EXPECT_EQ(one.routes[i].deformed, two.routes[i].deformed);
    EXPECT_EQ(one.routes[i].cost, two.routes[i].cost);
  }
}

TEST(RikcRouteSolve, BadOptionsAndTasksAreRefusedByName) {
  const auto c = crank2();
  const auto refused = [&](RikcSolveOptions o, const io::Config& config, const std::string& key) {
    try {
      (void)rikc_solve(*config.chain, *config.task, o);
      ADD_FAILURE() << key << " accepted";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  RikcSolveOptions o;
  o.deform = c.deform;
  auto fixed = o;
  fixed.deform.boundary = deform::PathBoundary::kFixed;
  refused(fixed, c, "start: required by deform.boundary fixed");
  auto fixed_end = o;
  fixed_end.deform.boundary = deform::PathBoundary::kFixedEnd;
  refused(fixed_end, c, "end: required by deform.boundary fixed_end");
  // a fixed start that is no configuration of the task's start point
  fixed.ends.start = JointVector::Zero(6);
  fixed.ends.start.value()[3] = fixed.ends.start.value()[4] = fixed.ends.start.value()[5] = 1.0;
  fixed.ends.end = fixed.ends.start;
  refused(fixed, c, "start: the fixed configuration at t = 0 lies on no feasible self-motion path");
  auto gap = o;
  gap.min_event_gap = 0.0;
  refused(gap, c, "min_event_gap");
  auto threads = o;
  threads.threads = -1;
  refused(threads, c, "threads");
  // periodic ends on a task that does not return to its start
  const auto open = io::parse_config(YAML::Load(
                                         "robot: {links: [0.46, 0.43, 0.11], vsa: {c0: 0.001, xi: 5.86, compliance_limits: [0.001, 10]}}\n"
                                         "task:\n  space: particle_planar\n  motion: {type: linear, start: [0.5, 0.0], end: [0.55, 0.05]}\n"
                                         "  compliance: {type: eigen, lambda2: 0.1, aspect_ratio: 2, angle: 0.3}\n"),
                                     "open task");
  refused(o, open, "periodic");
}

}  // namespace
}  // namespace bb::global
