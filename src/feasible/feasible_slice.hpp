#pragma once
// The feasible solution space at one task time, as Chapter 4's joint-limit analysis starts from it
// (Sec. 4.4): every feasible self-motion path of the task point (the manifold search), and the
// boundary-edge path (Sec. 4.4.1) from each of their limit-bounded ends, forward and backward in
// time, each end classified.
#include <vector>

#include "core/termination.hpp"
#include "feasible/boundary_edge_planner.hpp"
#include "selfmotion/manifold_search.hpp"

namespace bb::feasible {

struct BoundaryEdgeFromPath {
  int path = 0;               ///< index into FeasibleSlice::paths
  bool at_upper_end = false;  ///< from psi_max (else psi_min)
  int coordinate = -1;        ///< the saturated coordinate at that end
  bool upper = false;         ///< at its upper limit
  bool forward = true;        ///< toward t = 1 (else t = 0)
  BoundaryEdgeResult result;
};

struct FeasibleSlice {
  double t = 0.0;
  std::vector<selfmotion::SelfMotionPath> paths;
  std::vector<BoundaryEdgeFromPath> edges;
  bool complete = true;  ///< false: the termination condition stopped it (paths and edges so far)
};

/// Throws bb::InvalidInput for t outside [0, 1] or seeds < 1.
[[nodiscard]] FeasibleSlice feasible_slice(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task, double t,
                                           const instant::InstantaneousOptions& planner, int seeds,
                                           const TerminationCondition& stop = {});

}  // namespace bb::feasible
