// The termination condition every long operation polls (core/termination.hpp).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "core/error.hpp"
#include "core/run_control.hpp"
#include "core/termination.hpp"

namespace bb {
namespace {

TEST(TerminationCondition, ADefaultConditionNeverStops) {
  const TerminationCondition never;
  for (int i = 0; i < 1000; ++i) ASSERT_FALSE(never.should_stop());
  EXPECT_FALSE(never.has_deadline());
  EXPECT_TRUE(std::isinf(never.seconds_left()));
  EXPECT_FALSE(TerminationCondition::after_seconds(std::numeric_limits<double>::infinity()).has_deadline());
}

TEST(TerminationCondition, ADeadlinePassesAndTheEarlierOfTwoHolds) {
  EXPECT_TRUE(TerminationCondition::after_seconds(0.0).should_stop());
  const auto long_one = TerminationCondition::after_seconds(3600.0);
  EXPECT_FALSE(long_one.should_stop());
  EXPECT_GT(long_one.seconds_left(), 3500.0);
  const auto short_one = long_one.within(0.02);  // the earlier deadline wins ...
  EXPECT_LE(short_one.seconds_left(), 0.02);
  EXPECT_GT(long_one.within(7200.0).seconds_left(), 3500.0);  // ... and a later one does not extend it
  EXPECT_LT(long_one.within(7200.0).seconds_left(), 3600.0 + 1e-6);
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  EXPECT_TRUE(short_one.should_stop());
  EXPECT_EQ(short_one.seconds_left(), 0.0);
  EXPECT_FALSE(long_one.should_stop());
}

TEST(TerminationCondition, ACancelFlagStopsEveryCopy) {
  std::atomic<bool> cancel{false};
  const auto c = TerminationCondition::on_cancel(&cancel).within(3600.0);
  const auto copy = c;
  EXPECT_FALSE(copy.should_stop());
  std::thread([&] { cancel.store(true); }).join();
  EXPECT_TRUE(c.should_stop());
  EXPECT_TRUE(copy.should_stop());
}

TEST(TerminationCondition, PollsAreCountedOverAllCopies) {
  const auto c = TerminationCondition::after_polls(3);
  const auto copy = c;
  EXPECT_FALSE(c.should_stop());
  EXPECT_FALSE(copy.should_stop());
  EXPECT_TRUE(c.should_stop());  // the third poll
  EXPECT_TRUE(copy.should_stop());
}

TEST(TerminationCondition, BadBudgetsAreRefused) {
  EXPECT_THROW((void)TerminationCondition::after_seconds(-1.0), InvalidInput);
  EXPECT_THROW((void)TerminationCondition::after_seconds(std::nan("")), InvalidInput);
  EXPECT_THROW((void)TerminationCondition::after_polls(0), InvalidInput);
}

TEST(RunControl, ReportsOnlyWhereThereIsACallback) {
  int events = 0;
  RunControl silent;
  silent.report({"solve", "step 1", "", 0, 1, 0});
  RunControl counting{{}, [&](const ProgressEvent& e) { events += e.operation == "solve" ? 1 : 0; }};
  counting.report({"solve", "step 1", "", 0, 1, 0});
  counting.within(10.0).report({"solve", "step 2", "", 0, 1, 0});
  EXPECT_EQ(events, 2);
}

}  // namespace
}  // namespace bb
