// MUMPS's save estimate skipped (mumps_save_estimate.hpp): MUMPS's own calls of it must reach the
// toolkit's definition, or the walk over its structure they skip is back (7% of a bb solve). A
// binding that the dynamic linker did not make leaves skipped() at 0 and fails here.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "common/robots.hpp"
#include "common/synthetic_self_motion.hpp"
#include "deform/ipopt_deformation.hpp"
#include "deform/mumps_save_estimate.hpp"

namespace bb::deform {
namespace {

TEST(MumpsSaveEstimate, EveryMumpsFactorisationAndSolveSkipsIt) {
  if (!mumps_save_estimate::enabled()) GTEST_SKIP() << "configured with BBPLAN_SKIP_MUMPS_SAVE_ESTIMATE=OFF";
  const auto robots = testing::robot_cases();
  const auto& rc = robots.front();
  std::mt19937 rng(12);
  const ReducedDeformation problem = synthetic_free_deformation(rc.chain, rng, 12);
  struct Case {
    DeformationForm form;
    LinearSolver solver;
    bool mumps;
  };
  for (const Case c : {Case{DeformationForm::kSparse, LinearSolver::kMumps, true},
                       Case{DeformationForm::kDense, LinearSolver::kMumps, true},
                       Case{DeformationForm::kDense, LinearSolver::kLdl, false}}) {
    IpoptOptions o;
    o.form = c.form;
    o.linear_solver = c.solver;
    const long before = mumps_save_estimate::skipped();
    const DeformationResult r = deform_with_ipopt(problem, o);
    const long skipped = mumps_save_estimate::skipped() - before;
    ASSERT_TRUE(r.converged) << r.status;
    ASSERT_GE(r.iterations, 2);
    const std::string what = std::string(to_string(c.form)) + " form with " + to_string(c.solver);
    if (c.mumps) {
      // every iteration factorises and solves at least once; each MUMPS job estimates as it ends
      // and each solve as it starts
      EXPECT_GE(skipped, 2L * r.iterations) << what;
    } else {
      EXPECT_EQ(skipped, 0L) << what << ": no MUMPS there";
    }
  }
}

}  // namespace
}  // namespace bb::deform
