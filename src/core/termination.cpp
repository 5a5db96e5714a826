#include "core/termination.hpp"

#include <algorithm>
#include <string>

#include "core/error.hpp"

namespace bb {

TerminationCondition TerminationCondition::after_seconds(double seconds) {
  if (!(seconds >= 0.0)) throw InvalidInput("time budget: expected a non-negative number of seconds, got " + std::to_string(seconds));
  return TerminationCondition().within(seconds);
}

TerminationCondition TerminationCondition::on_cancel(const std::atomic<bool>* flag) {
  TerminationCondition c;
  c.cancel_ = flag;
  return c;
}

TerminationCondition TerminationCondition::after_polls(long n) {
  if (n < 1) throw InvalidInput("after_polls: expected at least 1 poll, got " + std::to_string(n));
  TerminationCondition c;
  c.polls_left_ = std::make_shared<std::atomic<long>>(n);
  return c;
}

TerminationCondition TerminationCondition::within(double seconds) const {
  TerminationCondition c = *this;
  // beyond ~30 years a deadline is no deadline (and would overflow the clock's representation)
  if (!(seconds < 1e9)) return c;
  const auto d = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::max(seconds, 0.0)));
  if (!c.deadline_ || d < *c.deadline_) c.deadline_ = d;
  return c;
}

bool TerminationCondition::should_stop() const {
  if (polls_left_ && polls_left_->fetch_sub(1, std::memory_order_relaxed) <= 1) return true;
  if (cancel_ && cancel_->load(std::memory_order_relaxed)) return true;
  return deadline_ && Clock::now() >= *deadline_;
}

double TerminationCondition::seconds_left() const {
  if (!deadline_) return std::numeric_limits<double>::infinity();
  return std::max(0.0, std::chrono::duration<double>(*deadline_ - Clock::now()).count());
}

}  // namespace bb
