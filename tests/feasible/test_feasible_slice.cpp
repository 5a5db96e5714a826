// The feasible space at one time (feasible/feasible_slice.hpp) on the crank of Sec. 4.6: the
// self-motion paths bounded by compliance limits, an edge from each bounded end in each direction.
#include <gtest/gtest.h>

#include <string>

#include "feasible/feasible_slice.hpp"
#include "io/config.hpp"

namespace bb::feasible {
namespace {

TEST(FeasibleSlice, EveryLimitBoundedEndOfTheCranksSelfMotionsStartsTwoEdges) {
  const auto c = io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/ch4_crank_gamma2.yaml");
  const auto slice = feasible_slice(*c.chain, *c.task, 0.5, c.planner, 64);
  ASSERT_TRUE(slice.complete);
  ASSERT_FALSE(slice.paths.empty());
  int bounded_ends = 0;
  for (const auto& p : slice.paths)
    for (const auto* stop : {&p.lower_stop(), &p.upper_stop()}) bounded_ends += stop->reason == selfmotion::StopReason::kLimit;
  EXPECT_EQ(static_cast<int>(slice.edges.size()), 2 * bounded_ends);  // forward and backward from t = 0.5
  for (const auto& e : slice.edges) {
    const auto& p = slice.paths[static_cast<size_t>(e.path)];
    const auto& stop = e.at_upper_end ? p.upper_stop() : p.lower_stop();
    EXPECT_EQ(stop.coordinate, e.coordinate);
    EXPECT_EQ(stop.upper, e.upper);
    ASSERT_FALSE(e.result.edge.samples.empty());
    EXPECT_EQ(e.result.edge.samples.front().t, 0.5);
  }
  const auto stopped = feasible_slice(*c.chain, *c.task, 0.5, c.planner, 64, TerminationCondition::after_polls(1));
  EXPECT_FALSE(stopped.complete);
  EXPECT_THROW((void)feasible_slice(*c.chain, *c.task, 1.5, c.planner, 64), InvalidInput);
  EXPECT_THROW((void)feasible_slice(*c.chain, *c.task, 0.5, c.planner, 0), InvalidInput);
}

}  // namespace
}  // namespace bb::feasible
