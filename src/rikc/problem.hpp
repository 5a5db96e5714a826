#pragma once
// A planning problem, the one object the global planners take: the arm, the task manipulation
// path, the redundancy-resolution criterion (the W of the cost (3.2)) and the end conditions.
// Immutable and cheap to copy (the chain and the task are shared).
#include <memory>

#include "rikc/actuator_map.hpp"
#include "rikc/end_conditions.hpp"
#include "rikc/planar_chain.hpp"
#include "rikc/task_manipulation_path.hpp"

namespace bb::rikc {

class Problem {
 public:
  /// Throws bb::InvalidInput when the task does not fit the chain, when an end the boundary holds
  /// has no configuration (or one is given for an end it does not hold), or when a fixed
  /// configuration has the wrong size, leaves the limits or misses its task point by more than 1e-6.
  Problem(PlanarChain chain, TaskManipulationPath task, Criterion criterion = Criterion::kActuatorVelocity,
          EndConditions ends = {});

  [[nodiscard]] const PlanarChain& chain() const { return *chain_; }
  [[nodiscard]] const TaskManipulationPath& task() const { return *task_; }
  [[nodiscard]] Criterion criterion() const { return criterion_; }
  [[nodiscard]] const EndConditions& ends() const { return ends_; }
  [[nodiscard]] PathBoundary boundary() const { return ends_.boundary; }

 private:
  std::shared_ptr<const PlanarChain> chain_;
  std::shared_ptr<const TaskManipulationPath> task_;
  Criterion criterion_;
  EndConditions ends_;
};

}  // namespace bb::rikc
