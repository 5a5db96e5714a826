#pragma once
// The manipulators and tasks of the thesis, built in code (shared by tests, benchmarks and the
// built-in default run). Every one is also written as a YAML config in experiments/.
#include "rikc/planar_chain.hpp"
#include "rikc/task_manipulation_path.hpp"

namespace bb::rikc {

/// 3R-VSA of Sec. 2.5 / 4.6: l = (0.46, 0.43, 0.11), VSA c0 = 0.001, xi = 5.86, [0.001, 10];
/// with gravity, link weights proportional to the lengths (Fig. 2.4).
PlanarChain three_r_vsa(bool gravity);
/// 5R-VSA of Sec. 2.6: l = (0.4, 0.3, 0.15, 0.1, 0.05), same VSA, horizontal plane (no gravity).
PlanarChain five_r_vsa();
/// Ch. 3 arm: l = (0.4, 1/3, 4/15), rigid, rho = (1, 0.6, 4/15) (Sec. 3.7.1).
PlanarChain chapter3_arm();

/// Block-sliding task (2.37)-(2.40): x_p = (0.3 + 0.4 t, 0.15), C = diag(lambda2 / gamma, lambda2),
/// lambda2 = 0.1, gamma = 11 - 10^t.
TaskManipulationPath block_sliding_task();
/// Crank task (4.16)-(4.18) with aspect ratio gamma (docs/errata.md §11).
TaskManipulationPath crank_task(double gamma);
/// 5R task of Sec. 2.6 with the corrected task vectors (docs/errata.md §10).
TaskManipulationPath five_r_task(TaskKind kind);

}  // namespace bb::rikc
