#pragma once
// The dynamic-programming baseline on a 3R-VSA compliance task (Ch. 4), with any ends: free,
// fixed (either or both) and periodic. No roadmap: at dp.times uniform task times both elbow
// poses' self-motion manifolds are sampled on one grid in psi (dp.spacing rad, rounded to divide a
// turn), and the feasible samples (configuration found off the twist alignments, every coordinate
// within its limits) are the states; a fixed end is the one state of its slice. A step joins two
// states of consecutive times with the same elbow pose (the dexterous W-sheet has no kinematic
// singularity to change it at) when no kinematic angle moves more than dp.max_joint_step, and
// costs (3.2) on the step (rikc_step_cost). Like the ladder graphs of Cartesian planners it checks
// the states, not the motion between them: a step may cross a twist alignment next to its
// coregular value, which is how a grid path passes a singularity branch at all (the branch is a
// point of the (t, psi) plane), and it may as well cut a narrow gap between feasible self-motion
// paths; the deformation then pulls the path onto the solution surface or does not converge (the
// result says which). A finer requirement (every grid cell the step sweeps feasible at its middle
// time) was tried and blocks every singularity branch: no gamma = 10 crank cycle exists on it at
// any grid tried (dp.spacing down to 0.005, dp.times up to 801). The cheapest
// grid path is found exactly: over every start with free ends, and with periodic ends the cheapest
// cycle (the same state at t = 0 and t = 1, any whole turns), found start by start in order of
// their lower bound (the free cost-to-go) and pruned by it. The grid path is then deformed with
// the deform section (Sec. 3.6) like the multi-start's seeds. It certifies nothing.
#include "core/run_control.hpp"
#include "deform/path_deformer.hpp"
#include "global/dp_options.hpp"
#include "global/dynamic_programming.hpp"
#include "rikc/end_conditions.hpp"
#include "rikc/task_manipulation_path.hpp"

namespace bb::global {

/// deform.boundary chooses the ends; fixed ends take ends.start / ends.end (on the task). The
/// result's route is the deformed path's class in words ("elbow up, turns 0 0 1"). Throws
/// bb::InvalidInput for a task that is not a particle_planar compliance task, a task point outside
/// the dexterous W-sheet (naming t), periodic ends on a task that does not return to its start, a
/// missing or infeasible fixed configuration, or a time with no feasible state (naming t).
[[nodiscard]] DpResult rikc_dynamic_programming(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                                                const deform::DeformOptions& deform, const rikc::EndConditions& ends,
                                                const DpOptions& dp, const RunControl& control = {});

}  // namespace bb::global
