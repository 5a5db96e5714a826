// Ipopt's clock (ipopt_clock.hpp): libipopt's own reads of its clock must reach the toolkit's
// definitions, or the getrusage system calls they replace are back (11% of a bb solve). A binding
// that the dynamic linker did not make leaves reads() at 0 and fails here.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "common/robots.hpp"
#include "common/synthetic_self_motion.hpp"
#include "deform/ipopt_clock.hpp"
#include "deform/ipopt_deformation.hpp"

namespace Ipopt {  // as IpUtils.hpp declares them (Number is double), without Ipopt's include path
double CpuTime();
double SysTime();
}  // namespace Ipopt

namespace bb::deform {
namespace {

TEST(IpoptClock, IpoptReadsTheToolkitsClockInEveryIteration) {
  if (!ipopt_clock::enabled()) GTEST_SKIP() << "configured with BBPLAN_IPOPT_CLOCK=OFF";
  const auto robots = testing::robot_cases();
  const auto& rc = robots.front();
  std::mt19937 rng(11);
  const ReducedDeformation problem = synthetic_free_deformation(rc.chain, rng, 12);
  for (const auto form : {DeformationForm::kSparse, DeformationForm::kDense}) {
    IpoptOptions o;
    o.form = form;
    const long before = ipopt_clock::reads();
    const DeformationResult r = deform_with_ipopt(problem, o);
    const long reads = ipopt_clock::reads() - before;
    ASSERT_TRUE(r.converged) << r.status;
    ASSERT_GE(r.iterations, 2);
    // each iteration times at least its function evaluations and its linear solve, each task
    // reading CpuTime and SysTime at its start and at its end
    EXPECT_GE(reads, 8L * r.iterations) << to_string(form);
  }
}

TEST(IpoptClock, IsTheMonotonicClockAndIpoptsCpuTimeIsIt) {
  if (!ipopt_clock::enabled()) GTEST_SKIP() << "configured with BBPLAN_IPOPT_CLOCK=OFF";
  double last = ipopt_clock::now();
  for (int i = 0; i < 1000; ++i) {
    const double a = ipopt_clock::now();
    const double b = Ipopt::CpuTime();  // the toolkit's, as libipopt's calls are bound
    EXPECT_GE(a, last);
    EXPECT_GE(b, a);
    EXPECT_LT(b - a, 1.0);  // the same clock, read a moment later
    EXPECT_EQ(Ipopt::SysTime(), 0.0);
    last = b;
  }
}

}  // namespace
}  // namespace bb::deform
