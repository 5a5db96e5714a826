#pragma once
// The dynamic-programming baseline: the ladder-graph approach of Cartesian path planners
// (Descartes) and of DP redundancy resolution. At `times` uniform task times every self-motion
// manifold is found (manifold search) and sampled every `spacing` of W-arc length; a transition
// between samples at consecutive times costs 1/2 dq^T W dq / dt (angles by their nearest lift) and
// is allowed when no joint moves more than max_joint_step; the cheapest grid path is found by
// dynamic programming, lifted into a continuous joint path, then deformed like the bb-algorithm's
// complete paths.
#include <limits>
#include <string>

#include "core/run_control.hpp"
#include "global/dp_options.hpp"
#include "global/solver.hpp"

namespace bb::global {

struct DpResult {
  double grid_cost = std::numeric_limits<double>::infinity();  ///< of the best grid path
  double cost = std::numeric_limits<double>::infinity();       ///< after deformation
  bool deformed = false;
  std::string route;   ///< of the deformed path ("" when not a roadmap route)
  Samples grid_path, path;
  long states = 0;     ///< grid samples, all times
  /// The termination condition ended it: in the grid or the DP (no grid path), or in the deformation
  /// (the grid path stands, `deformed` false)
  bool terminated = false;
  double seconds_grid = 0, seconds_dp = 0, seconds_deformation = 0, seconds_total = 0;
};

[[nodiscard]] DpResult dynamic_programming(const rikc::Problem& problem, const SolveOptions& options, const DpOptions& dp,
                                           const RunControl& control = {});

}  // namespace bb::global
