#pragma once
// The ends of a baseline on a 3R-VSA compliance task (Ch. 4; the multi-start and the DP): which
// ends deform.boundary holds, checked against the task and the fixed configurations.
#include <optional>
#include <string>

#include "arms/planar_3r_vsa/rikc_self_motion_manifolds.hpp"
#include "rikc/end_conditions.hpp"
#include "rikc/task_manipulation_path.hpp"

namespace bb::global {

struct RikcTaskEnds {
  bool periodic = false, fixed_start = false, fixed_end = false;
  std::optional<arms::Elbow> elbow;  ///< the fixed configurations' elbow pose (none without one)
};

/// Throws bb::InvalidInput, `who` naming the baseline where the task is wrong: a task that is not
/// particle_planar with compliance, periodic ends on a task with x(1) != x(0) (1e-9), a fixed end
/// without its configuration, one that is no feasible configuration of the task (off its
/// self-motion manifolds or outside the limits), or fixed ends of two elbow poses (no path in the
/// dexterous W-sheet, which has no kinematic singularity, joins them).
[[nodiscard]] RikcTaskEnds rikc_task_ends(const arms::RikcSelfMotionManifolds& manifolds, const rikc::TaskManipulationPath& task,
                                          rikc::PathBoundary boundary, const rikc::EndConditions& ends, const std::string& who);

}  // namespace bb::global
