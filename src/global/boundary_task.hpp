#pragma once
// The boundary conditions of a solve (Sec. 3.2.2) as the task and roadmap the steps work on:
// periodic ends shift a cycle onto a coregular value (Sec. 3.4.3), fixed ends put their
// configurations into the roadmap; and the way back from the shifted task's time.
#include "global/solve_options.hpp"

namespace bb::global {

/// The task and the roadmap options of a solve with options.deform.boundary: periodic ends shift
/// a cyclic task to start on its first coregular value (the shift is that time) and close the
/// roadmap; fixed ends add their configurations. Throws bb::InvalidInput for a task that cannot
/// have those ends (periodic: not a cycle, or no coregular value; fixed: a configuration missing).
struct BoundaryTask {
  rikc::TaskManipulationPath task;
  roadmap::RoadmapOptions roadmap;
  double shift = 0.0;  ///< task time of the shifted task's t = 0
};
[[nodiscard]] BoundaryTask boundary_task(const rikc::Problem& problem, const roadmap::BifurcationModel& model,
                                         const SolveOptions& options);
/// A cyclic path of the shifted task (time tau, q(1) = q(0) up to whole turns) back in the task's
/// own time t = tau + shift modulo 1, in increasing t, the part moved across t = 1 = 0 lifted by
/// the whole turns; t = 0 and 1 are samples, projected onto the task.
[[nodiscard]] Samples unshift(const Samples& path, double shift, const rikc::PlanarChain& chain,
                              const rikc::TaskManipulationPath& task);

}  // namespace bb::global
