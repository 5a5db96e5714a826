#pragma once
// The multi-start baseline on a 3R-VSA compliance task (Ch. 4), free or periodic ends: N seeds
// equally spaced in psi over the feasible self-motion paths of the task start (both elbow poses,
// RikcSelfMotionManifolds::feasible_paths), from each an instantaneous path (qdot_N = 0, (3.8));
// with periodic ends the bi-directional planner (Sec. 3.5) closes it instead, from the seed at t = 0
// to the same configuration at t = 1 turned by the whole turns the instantaneous path made (so that
// the cycles that wind a joint are reached too); each deformed (Sec. 3.6) with the route solve's
// options. Distinct optima: a different elbow pose or winding, or a cost that differs by more than
// the tolerance. The baseline certifies nothing; it is the yardstick of rikc_solve.
#include "core/run_control.hpp"
#include "deform/path_deformer.hpp"
#include "global/multistart.hpp"
#include "rikc/task_manipulation_path.hpp"

namespace bb::global {

/// deform: boundary free or periodic (periodic needs x(1) = x(0)). Each distinct optimum's route is
/// its class in words ("elbow up, turns 0 0 1"). Throws bb::InvalidInput for other ends, a task that
/// is not a particle_planar compliance task, or a task start outside the dexterous W-sheet.
[[nodiscard]] MultistartResult rikc_multistart(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                                               const deform::DeformOptions& deform, const MultistartOptions& ms,
                                               const RunControl& control = {});

}  // namespace bb::global
