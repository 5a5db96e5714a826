#pragma once
// The multi-start baseline on a 3R-VSA compliance task (Ch. 4), with any ends. Free ends: N seeds
// equally spaced in psi over the feasible self-motion paths of the task start (both elbow poses,
// RikcSelfMotionManifolds::feasible_paths), from each an instantaneous path (qdot_N = 0, (3.8)).
// Periodic ends: the bi-directional planner (Sec. 3.5) closes each instead, from the seed at t = 0
// to the same configuration at t = 1 turned by the whole turns the instantaneous path made (so that
// the cycles that wind a joint are reached too). Fixed ends: the seeds lie on the feasible paths of
// the fixed configuration's elbow pose at the other end (fixed_start: t = 1, fixed_end: t = 0,
// both: t = 1/2, a via point, Sec. 3.5.2), each lifted to the turn nearest the fixed configuration,
// and the bi-directional planner joins them to it. Each initial path is deformed (Sec. 3.6) with
// the route solve's options. Distinct optima: a different elbow pose or winding, or a cost that
// differs by more than the tolerance. The baseline certifies nothing; it is the yardstick of
// rikc_solve.
#include "core/run_control.hpp"
#include "deform/path_deformer.hpp"
#include "global/multistart.hpp"
#include "rikc/end_conditions.hpp"
#include "rikc/task_manipulation_path.hpp"

namespace bb::global {

/// deform.boundary chooses the ends (periodic needs x(1) = x(0); fixed ends take ends.start /
/// ends.end, on the task). Each distinct optimum's route is its class in words ("elbow up, turns 0 0
/// 1"). Throws bb::InvalidInput for a task that is not a particle_planar compliance task, a seed time
/// outside the dexterous W-sheet, a missing or infeasible fixed configuration, or fixed ends of two
/// elbow poses (no path in the dexterous W-sheet joins them).
[[nodiscard]] MultistartResult rikc_multistart(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                                               const deform::DeformOptions& deform, const MultistartOptions& ms,
                                               const RunControl& control = {}, const rikc::EndConditions& ends = {});

}  // namespace bb::global
