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
};

struct StartProjection {
  JointVector q;                 ///< the projected configuration, on the task
  double distance = 0.0;         ///< |q - q_guess|
  double initial_task_error = 0; ///< |f(q_guess) - x(t)|
  double task_error = 0;         ///< |f(q) - x(t)| after the projection
  int iterations = 0;
};

/// The same onto one task point x of a task space (used for seeds of self-motion manifolds).
[[nodiscard]] StartProjection project_onto_task_point(const rikc::PlanarChain& chain, const rikc::TaskSpace& space,
                                                      const TaskVector& x, const JointVector& q_guess,
                                                      const ProjectionOptions& options = {},
                                                      const std::string& where = "t = 0");

/// Throws bb::InvalidInput when the iteration does not converge (unreachable task point or
/// singular start), when the projection leaves the limits, or when the distance moved exceeds the
/// tolerance; each message names the values.
[[nodiscard]] StartProjection project_onto_task(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                                                double t, const JointVector& q_guess,
                                                const ProjectionOptions& options = {});

/// Throws bb::InvalidInput naming the first time t at which the task's position is out of the
/// chain's reach, or inside its inner dead zone (closer to the base than any configuration reaches).
void check_reachable(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task, int samples = 1001);

}  // namespace bb::instant
