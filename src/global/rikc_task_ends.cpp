#include "global/rikc_task_ends.hpp"

#include "core/error.hpp"

namespace bb::global {

RikcTaskEnds rikc_task_ends(const arms::RikcSelfMotionManifolds& manifolds, const rikc::TaskManipulationPath& task,
                            rikc::PathBoundary boundary, const rikc::EndConditions& ends, const std::string& who) {
  const auto& space = task.space();
  if (space.kind != rikc::TaskKind::kParticlePlanar || !space.compliance)
    throw InvalidInput(who + ": the 3R-VSA baseline needs a particle_planar task with compliance, got a " + space.name() + " task");
  RikcTaskEnds out;
  out.periodic = boundary == rikc::PathBoundary::kPeriodic;
  out.fixed_start = rikc::holds_end(boundary, 0);
  out.fixed_end = rikc::holds_end(boundary, 1);
  const std::string name = rikc::to_string(boundary);
  if (out.fixed_start && !ends.start) throw InvalidInput("start: required by deform.boundary " + name);
  if (out.fixed_end && !ends.end) throw InvalidInput("end: required by deform.boundary " + name);
  TaskVector x0, x1;
  task.evaluate(0.0, x0);
  task.evaluate(1.0, x1);
  if (out.periodic && (x1 - x0).norm() > 1e-9)
    throw InvalidInput("deform.boundary: periodic ends need a task that returns to its start, but x(1) is " +
                       std::to_string((x1 - x0).norm()) + " from x(0)");
  for (int end = 0; end < 2; ++end) {
    if (!(end == 0 ? out.fixed_start : out.fixed_end)) continue;
    const JointVector& q = end == 0 ? *ends.start : *ends.end;
    const TaskVector& x = end == 0 ? x0 : x1;
    const auto elbow = manifolds.elbow_of(Vector2(x[0], x[1]), Eigen::Vector3d(q[0], q[1], q[2]));
    if (!elbow || !manifolds.within_limits(q))
      throw InvalidInput(std::string(end == 0 ? "start" : "end") + ": the fixed configuration at t = " + std::to_string(end) +
                         " is no feasible configuration of the task (off the task's self-motion manifolds or outside the limits)");
    if (out.elbow && *out.elbow != *elbow)
      throw InvalidInput("end: the fixed configurations at t = 0 and 1 have different elbow poses (no path in the dexterous W-sheet joins them)");
    out.elbow = elbow;
  }
  return out;
}

}  // namespace bb::global
