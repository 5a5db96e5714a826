#pragma once
// Projection of a start configuration near the task (such as the thesis's rounded printed values)
// onto the task: minimum-norm Newton steps q <- q - J^# (f(q) - x(t)) (W = I), reporting the
// distance moved. A configuration farther than a tolerance is rejected.
#include "rikc/planar_chain.hpp"
#include "rikc/task_manipulation_path.hpp"
#include "rikc/types.hpp"

#include <string>

namespace bb::instant {

struct ProjectionOptions {
  double tolerance = 0.05;           ///< largest accepted distance |q - q_guess| (Euclidean, joint space)
  double task_tolerance = 1e-12;     ///< max-norm task error that ends the iteration
  int max_iterations = 50;
  /// What is projected, as the messages name it: "start" (a configuration of the config's `start`,
  /// whose tolerance is start.projection_tolerance) or another name ("a node of the path").
  std::string subject = "start";
};

/// The outcome of a projection. Only kProjected puts q on the task; the others name why not.
enum class ProjectionStatus {
  kProjected,
  kGuessOutsideLimits,  ///< the configuration to project is outside the limits
  kNotConverged,        ///< no convergence within max_iterations (unreachable point, singular guess)
  kStalled,             ///< no Newton step decreases the task error
  kLeftLimits,          ///< the projected configuration is outside the limits
  kTooFar,              ///< it moved farther than the tolerance
};
[[nodiscard]] const char* to_string(ProjectionStatus status);

struct StartProjection {
  ProjectionStatus status = ProjectionStatus::kProjected;
  std::string message;           ///< why not kProjected, naming the values ("" when projected)
  [[nodiscard]] bool ok() const { return status == ProjectionStatus::kProjected; }
  JointVector q;                 ///< the projected configuration, on the task (when ok())
  double distance = 0.0;         ///< |q - q_guess|
  double initial_task_error = 0; ///< |f(q_guess) - x(t)|
  double task_error = 0;         ///< |f(q) - x(t)| after the projection
  int iterations = 0;
};

/// The same onto one task point x of a task space (seeds of self-motion manifolds, the nodes of a
/// deformation, joins): every numerical outcome is a status, the message saying why; throws
/// bb::InvalidInput only for a configuration of the wrong size.
[[nodiscard]] StartProjection project_onto_task_point(const rikc::PlanarChain& chain, const rikc::TaskSpace& space,
                                                      const TaskVector& x, const JointVector& q_guess,
                                                      const ProjectionOptions& options = {},
                                                      const std::string& where = "t = 0");

/// A configuration given by the user (a start or end) onto x(t): throws bb::InvalidInput with the
/// status's message when the projection is not kProjected (the iteration does not converge: an
/// unreachable task point or a singular start; the projection leaves the limits; the distance
/// moved exceeds the tolerance).
[[nodiscard]] StartProjection project_onto_task(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                                                double t, const JointVector& q_guess,
                                                const ProjectionOptions& options = {});

/// Throws bb::InvalidInput naming the first time t at which the task's position is out of the
/// chain's reach, or inside its inner dead zone (closer to the base than any configuration reaches).
void check_reachable(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task, int samples = 1001);

}  // namespace bb::instant
