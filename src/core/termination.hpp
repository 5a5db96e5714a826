#pragma once
// When a long operation must stop (OMPL's PlannerTerminationCondition): a wall-clock deadline, a
// cancel flag set from another thread (a signal handler, a GUI), or both. Every long loop of the
// toolkit (tracing, roadmap, deformation, the bb-algorithm, its baselines) takes one and polls it;
// what it returns when stopped is a valid partial result labelled with a status, never an
// exception. Iteration budgets stay in each algorithm's options.
#include <atomic>
#include <chrono>
#include <limits>
#include <memory>
#include <optional>

namespace bb {

class TerminationCondition {
 public:
  using Clock = std::chrono::steady_clock;

  /// Never stops.
  TerminationCondition() = default;
  /// Stops `seconds` from now (infinity: never). Throws bb::InvalidInput for a negative or NaN budget.
  [[nodiscard]] static TerminationCondition after_seconds(double seconds);
  /// Stops when *flag becomes true; the flag must outlive the condition and every copy of it.
  [[nodiscard]] static TerminationCondition on_cancel(const std::atomic<bool>* flag);
  /// Stops from the n-th poll of should_stop() on, counted over this condition and all its copies:
  /// a deterministic budget of work (tests stop an operation at a chosen point with it).
  [[nodiscard]] static TerminationCondition after_polls(long n);

  /// This condition, stopping at the latest `seconds` from now as well.
  [[nodiscard]] TerminationCondition within(double seconds) const;

  /// True once the deadline has passed or the flag is set.
  [[nodiscard]] bool should_stop() const;
  /// Seconds to the deadline (0 once passed), infinity without one.
  [[nodiscard]] double seconds_left() const;
  [[nodiscard]] bool has_deadline() const { return deadline_.has_value(); }

 private:
  std::optional<Clock::time_point> deadline_;
  const std::atomic<bool>* cancel_ = nullptr;
  std::shared_ptr<std::atomic<long>> polls_left_;  ///< after_polls: shared by the copies
};

}  // namespace bb
