#pragma once
// The feasible RIKC solution surface of the 3R-VSA sampled on a (t, psi) grid, both elbow poses
// (the pictures of Figs. 4.10b-4.11b, and the independent check of the bb-roadmap's connectivity):
// at every grid point the closed-form configuration of Sec. 4.2.2, whether it lies within the
// limits, and its manifold's identification number. (The class count samples its own grid:
// surface_classes.hpp.)
#include <vector>

#include "arms/planar_3r_vsa/rikc_self_motion_manifolds.hpp"
#include "rikc/task_manipulation_path.hpp"

namespace bb::arms {

struct SurfaceSamplingOptions {
  int times = 201;        ///< uniform slices t_k = k / (times - 1)
  int psi_samples = 720;  ///< per elbow: psi_j = -pi + (j + 1/2) 2 pi / psi_samples
};

struct SampledSolutionSurface {
  std::vector<double> times, psi;
  /// Per (slice, elbow, psi sample), row-major in that order: the manifold (0 where the synthesis
  /// is singular), feasibility and q_c.
  std::vector<int> manifold;
  std::vector<char> feasible;
  std::vector<Eigen::Vector3d> compliances;

  [[nodiscard]] size_t index(int slice, Elbow elbow, int j) const {
    return (static_cast<size_t>(slice) * 2 + static_cast<size_t>(elbow)) * psi.size() + static_cast<size_t>(j);
  }
};

/// Throws bb::InvalidInput for fewer than 2 times or 8 psi samples, more than 2e7 grid points, or
/// a slice outside the dexterous W-sheet (naming its time).
[[nodiscard]] SampledSolutionSurface sample_solution_surface(const RikcSelfMotionManifolds& manifolds,
                                                             const rikc::TaskManipulationPath& task,
                                                             const SurfaceSamplingOptions& options = {});

}  // namespace bb::arms
