// Budgets hold in wall-clock time: a time budget ends the solve and the multi-start within the
// margin the README promises, the budget plus 10% or 1 s, whichever is more (one Ipopt iteration
// or one instantaneous path past the deadline, then the result is written). Wall time needs the
// machine: CTest runs these alone (RUN_SERIAL).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <string>

#include "global/multistart.hpp"
#include "global/solver.hpp"
#include "io/config.hpp"

namespace bb::global {
namespace {

io::Config load(const std::string& name) {
  return io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/" + name + ".yaml");
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// the promised margin over a budget of b seconds
double margin(double b) { return std::max(0.1 * b, 1.0); }

// The 12-crossing task takes minutes; a budget of 2 s ends it within the margin, in some step,
// with bounds that still hold (never certified, since no class was searched to a culling bound).
TEST(Budget, ATimeBudgetEndsTheTwelveCrossingSolveWithinTheMargin) {
  const auto c = load("ch3_general");
  SolveOptions o = c.bb;
  o.time_budget = 2.0;
  std::vector<std::string> stages;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = solve(io::make_problem(c), o, {{}, [&](const ProgressEvent& e) { stages.push_back(e.stage); }});
  const double took = seconds_since(t0);
  EXPECT_LE(took, 2.0 + margin(2.0));
  EXPECT_EQ(r.stop, SolveStop::kTerminated);
  EXPECT_FALSE(r.terminated_in.empty());
  EXPECT_FALSE(r.certified);
  EXPECT_FALSE(r.certified_without_left);
  EXPECT_LE(r.lower_bound_without_left, r.best_cost);
  ASSERT_FALSE(stages.empty());
  EXPECT_EQ(stages.front(), "step 1");
  EXPECT_EQ(stages.back(), "done");
  RecordProperty("seconds", std::to_string(took));
}

// The four-crossing task: one Ipopt iteration of its complete deformations takes milliseconds. (On
// the 12-crossing task one iteration with the dense exact Hessian took up to about 1 s, and the
// multi-start overran a 2 s budget by 1.06 s; the sparse form takes milliseconds there too.)
TEST(Budget, ATimeBudgetEndsTheMultistartWithTheSeedsDone) {
  const auto c = load("ch3_four_crossings");
  MultistartOptions ms = c.multistart;
  ms.seeds = 1000;
  ms.time_budget = 2.0;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = multistart(io::make_problem(c), c.bb, ms);
  EXPECT_LE(seconds_since(t0), 2.0 + margin(2.0));
  EXPECT_TRUE(r.terminated);
  EXPECT_STREQ(r.stop_reason(), "time budget");
  EXPECT_LT(r.seeds, 1000);
  EXPECT_LE(static_cast<int>(r.costs.size()), r.seeds);
}

}  // namespace
}  // namespace bb::global

namespace bb::global {
namespace {

// Every result of a solve but its seconds and its look-ahead counts, compared to the last bit
// (costs with ==, not a tolerance)
void expect_same_solve(const SolveResult& a, const SolveResult& b) {
  EXPECT_EQ(a.best_cost, b.best_cost);
  EXPECT_EQ(a.best_route, b.best_route);
  EXPECT_EQ(a.certified, b.certified);
  EXPECT_EQ(a.stop, b.stop);
  EXPECT_EQ(a.promising_classes, b.promising_classes);
  EXPECT_EQ(a.promising_after_window_bounds, b.promising_after_window_bounds);
  EXPECT_EQ(a.deformed_classes, b.deformed_classes);
  EXPECT_EQ(a.complete_deformations, b.complete_deformations);
  EXPECT_EQ(a.left_class, b.left_class);
  EXPECT_EQ(a.unsearched_classes, b.unsearched_classes);
  EXPECT_EQ(a.lower_bound_not_deformed, b.lower_bound_not_deformed);
  EXPECT_EQ(a.gap, b.gap);
  EXPECT_EQ(a.window_bounds_computed, b.window_bounds_computed);
  EXPECT_EQ(a.window_bounds_failed, b.window_bounds_failed);
  EXPECT_EQ(a.window_bounds_lowered_by_least_travel, b.window_bounds_lowered_by_least_travel);
  EXPECT_EQ(a.culled_by_window_bounds, b.culled_by_window_bounds);
  EXPECT_EQ(a.bound_repairs, b.bound_repairs);
  EXPECT_EQ(a.deepened_repairs, b.deepened_repairs);
  EXPECT_EQ(a.repair_rounds, b.repair_rounds);
  EXPECT_EQ(a.worst_bound_violation, b.worst_bound_violation);
  EXPECT_EQ(a.promising_counted, b.promising_counted);
  EXPECT_EQ(a.lower_bound_without_left, b.lower_bound_without_left);
  ASSERT_EQ(a.subtasks.size(), b.subtasks.size());
  for (size_t k = 0; k < a.subtasks.size(); ++k) {
    EXPECT_EQ(a.subtasks[k].best, b.subtasks[k].best) << "sub-task " << k;
    EXPECT_EQ(a.subtasks[k].optima, b.subtasks[k].optima) << "sub-task " << k;
  }
  ASSERT_EQ(a.local_optima.size(), b.local_optima.size());
  for (size_t i = 0; i < a.local_optima.size(); ++i) {
    EXPECT_EQ(a.local_optima[i].cost, b.local_optima[i].cost);
    EXPECT_EQ(a.local_optima[i].route, b.local_optima[i].route);
    EXPECT_EQ(a.local_optima[i].lower_bound, b.local_optima[i].lower_bound);
  }
}

// Steps 2-3 run one sub-task per thread and collect by sub-task, a window bound deforms its initial
// paths on the threads and judges them in order (session 18), Step 5 bounds and deforms routes
// ahead of their commits (session 24): the same solve at 1 and 2 threads, to the last bit, on the
// four-crossing task (5 sub-tasks). One thread takes nothing ahead.
TEST(Threads, TheSolveIsTheSameAtOneAndTwoThreads) {
  const auto c = load("ch3_four_crossings");
  SolveOptions one = c.bb, two = c.bb;
  one.threads = 1;
  two.threads = 2;
  const auto problem = io::make_problem(c);
  const SolveResult a = solve(problem, one), b = solve(problem, two);
  EXPECT_GT(a.window_bounds_computed, 0);
  expect_same_solve(a, b);
  EXPECT_EQ(a.deformations_ahead, 0);
  // (the DP's upper bound is the optimum, so none is discarded; no repair round takes a class again)
  ASSERT_EQ(b.repair_rounds, 0);
  EXPECT_EQ(b.deformations_ahead, b.deformed_classes);
  RecordProperty("seconds_one_thread", std::to_string(a.seconds.total));
  RecordProperty("seconds_two_threads", std::to_string(b.seconds.total));
}

// Without the priming the best cost falls during Step 5, while classes taken ahead with the higher
// one are deformed: those the commit does not reach (the loop stops first at the lower best cost)
// are discarded and their routes go back to the queue, whose next bound the certificate reads. No
// window bounds, so that the routes are taken ahead as fast as their initial paths are built (4 of
// 10 discarded, measured).
TEST(Threads, DeformationsAheadOfAFallingBestCostLeaveTheSolveAsOneThreadHasIt) {
  const auto c = load("ch3_four_crossings");
  SolveOptions one = c.bb;
  one.prime_with_dp = false;
  one.prime_upper_bound = 0;
  one.bound_window = 1;
  one.threads = 1;
  SolveOptions two = one;
  two.threads = 2;
  const auto problem = io::make_problem(c);
  const SolveResult a = solve(problem, one), b = solve(problem, two);
  expect_same_solve(a, b);
  EXPECT_TRUE(b.certified);
  // (how many are discarded depends on the threads' timing; the loop stops with 8 built ahead)
  EXPECT_GT(b.deformations_ahead_discarded, 0) << "nothing discarded: the test no longer tests the give-back";
  ASSERT_EQ(b.repair_rounds, 0);
  EXPECT_EQ(b.deformations_ahead - b.deformations_ahead_discarded, b.deformed_classes);
}

}  // namespace
}  // namespace bb::global
