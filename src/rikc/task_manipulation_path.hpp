#pragma once
// A task manipulation path x(t) = [x_p(t); x_c(t)], t in [0, 1] (Sec. 2.2.2), with its analytic
// derivative: a motion path and, for compliance tasks, a compliance path.
#include <memory>

#include "rikc/compliance_path.hpp"
#include "rikc/motion_path.hpp"
#include "rikc/task_space.hpp"

namespace bb::rikc {

class TaskManipulationPath {
 public:
  /// compliance may be null (kinematics-only task). Throws bb::InvalidInput when the motion or the
  /// compliance does not fit the task space.
  TaskManipulationPath(TaskSpace space, std::shared_ptr<const MotionPath> motion,
                       std::shared_ptr<const CompliancePath> compliance);

  [[nodiscard]] const TaskSpace& space() const { return space_; }
  /// x(t), and dx/dt when xdot is given.
  void evaluate(double t, TaskVector& x, TaskVector* xdot = nullptr) const;
  [[nodiscard]] ComplianceMatrix compliance(double t) const;
  /// Checks that C_x(t) is symmetric positive definite at `samples` uniform times; throws
  /// bb::InvalidInput naming the first time where it is not.
  void validate(int samples = 1001) const;
  /// The sub-task path on [t0, t1] as its own task on [0, 1]: y(tau) = x(t0 + tau (t1 - t0)), so
  /// dy/dtau = (t1 - t0) dx/dt. A joint path's cost (3.2) over the window is the window task's cost
  /// divided by (t1 - t0). Throws bb::InvalidInput unless 0 <= t0 < t1 <= 1.
  [[nodiscard]] TaskManipulationPath window(double t0, double t1) const;
  /// A cyclic task started at t0: y(tau) = x(tau + t0) for tau + t0 <= 1, else x(tau + t0 - 1).
  /// Meant for cycles (cycle_gap() ~ 0), where y is as smooth as x. Throws unless 0 <= t0 < 1.
  [[nodiscard]] TaskManipulationPath shifted(double t0) const;
  /// How far the path is from a cycle: the largest difference of x and of dx/dt between t = 1 and 0.
  [[nodiscard]] double cycle_gap() const;

 private:
  TaskSpace space_;
  std::shared_ptr<const MotionPath> motion_;
  std::shared_ptr<const CompliancePath> compliance_;
};

}  // namespace bb::rikc
