// The per-step kernel of the instantaneous planner allocates nothing: global operator new is
// counted around many calls of it.
#include <gtest/gtest.h>


#include <algorithm>
#include <cmath>
#include <random>

#include "common/allocation_counter.hpp"
#include "common/thesis_runs.hpp"
#include "deform/block_kkt_factorisation.hpp"
#include "instant/weighted_pseudoinverse.hpp"



namespace bb::instant {
namespace {

// The pseudoinverse's factor and solves, on every size the bounded types allow (m <= 9 rows),
// allocate nothing once its workspace exists
TEST(Allocation, PseudoinverseFactorAndSolvesAllocateNothing) {
  std::mt19937 rng(4);
  std::normal_distribution<double> g;
  for (int m = 1; m <= kMaxTaskCoordinates; ++m) {
    const int n = m + 1;
    TaskJacobian J(m, n);
    JointMatrix W(n, n);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) J(i, j) = g(rng);
    W.setIdentity();
    W.diagonal().array() += 0.5;
    TaskVector b(m);
    b.setOnes();
    JointVector pref(n), v(n);
    pref.setOnes();
    WeightedPseudoinverse p;
    (void)p.factor(J, W);  // warm up
    const long before = testing::allocations();
    for (int k = 0; k < 20; ++k) {
      const auto info = p.factor(J, W);
      EXPECT_EQ(info.rank, m);
      p.solve(b, v);
      p.solve_about(b, pref, v);
    }
    EXPECT_EQ(testing::allocations() - before, 0) << m << " x " << n;
  }
}

// The block LDL^T's factorisations and solves, block and dense, allocate nothing: every workspace is
// the caller's (Ipopt's arrays). A chain of 20 groups of 1 + 2 * 3 rows, the sparse form's shape.
TEST(Allocation, BlockKktFactorisationAndSolvesAllocateNothing) {
  const int groups = 20, size = 7, n = groups * size;
  std::vector<int> group(static_cast<size_t>(n)), irn, icn;
  std::vector<double> a;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (int i = 0; i < n; ++i) group[static_cast<size_t>(i)] = i / size;
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - size - 3); j <= i; ++j) {
      const bool constraint_pair = i % size >= 4 && j % size >= 4 && i != j;  // no constraint-constraint entries
      if (constraint_pair) continue;
      irn.push_back(i + 1), icn.push_back(j + 1);
      a.push_back(i == j ? (i % size >= 4 ? 0.0 : 3.0) : u(rng));
    }
  bb::deform::BlockKktFactorisation f;
  ASSERT_TRUE(f.analyse(group, n, static_cast<int>(a.size()), irn.data(), icn.data(), nullptr));
  std::vector<double> factors(std::max(f.factor_doubles(), f.dense_doubles())), rhs(static_cast<size_t>(n), 1.0),
      work(static_cast<size_t>(n));
  std::vector<int> pivots(f.factor_ints());
  (void)f.factorise(a.data(), factors.data(), pivots.data());  // warm up
  const long before = testing::allocations();
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(f.factorise(a.data(), factors.data(), pivots.data()).status, bb::deform::BlockKktFactorisation::Status::kOk);
    f.solve(factors.data(), pivots.data(), rhs.data(), work.data());
    EXPECT_EQ(f.factorise_dense(a.data(), factors.data(), pivots.data()).status, bb::deform::BlockKktFactorisation::Status::kOk);
    f.solve_dense(factors.data(), pivots.data(), rhs.data(), work.data());
  }
  EXPECT_EQ(testing::allocations(), before);
  EXPECT_TRUE(std::all_of(rhs.begin(), rhs.end(), [](double x) { return std::isfinite(x); }));
}

TEST(Allocation, AdmissibleVelocityKernelAllocatesNothing) {
  for (const auto& run : testing::chapter2_runs()) {
    InstantaneousOptions o;
    o.criterion = run.criterion;
    const auto start = project_onto_task(run.chain, run.task, 0.0, run.printed_start);
    InstantaneousPlanner planner(run.chain, run.task, o);
    JointVector qdot;
    (void)planner.admissible_velocity(0.0, start.q, 1e-3, qdot);  // warm up
    const long before = testing::allocations();
    for (int k = 0; k < 100; ++k) (void)planner.admissible_velocity(0.001 * k, start.q, 1e-3, qdot);
    EXPECT_EQ(testing::allocations() - before, 0) << run.name;
  }
}

}  // namespace
}  // namespace bb::instant

namespace bb::instant {
namespace {

// A whole plan allocates a fixed amount (the sample buffer, event list, messages), not an amount
// per step: two runs whose step counts differ fivefold allocate the same number of times, to within
// the growth of the event list.
TEST(Allocation, PlanAllocatesNothingPerStep) {
  const auto runs = testing::chapter2_runs();
  const auto& run = runs[3];  // 5R general, actuator norm
  const auto start = project_onto_task(run.chain, run.task, 0.0, run.printed_start);
  auto count = [&](double max_step, int& steps) {
    InstantaneousOptions o;
    o.max_step = max_step;
    InstantaneousPlanner planner(run.chain, run.task, o);
    const long before = testing::allocations();
    const auto r = planner.plan(start.q);
    steps = r.accepted_steps + r.rejected_steps;
    return testing::allocations() - before - static_cast<long>(r.events.size());
  };
  int coarse_steps = 0, fine_steps = 0;
  const long coarse = count(5e-3, coarse_steps);
  const long fine = count(1e-3, fine_steps);
  ASSERT_GT(fine_steps, 4 * coarse_steps);
  EXPECT_EQ(fine, coarse) << coarse_steps << " vs " << fine_steps << " steps";
}

}  // namespace
}  // namespace bb::instant
