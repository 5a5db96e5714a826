#pragma once
// A low-cost joint path in a route's class of the 3R-VSA's bb-roadmap, the seed of its complete
// deformation (Step 5): dynamic programming over the route's feasible self-motion paths. At each
// slice time the route's feasible path (rikc_route_feasible_interval) is sampled on a fixed grid
// in psi (multiples of psi_step, so that a path that keeps its psi pays nothing for moving
// samples); a step between two samples of consecutive slices, at most max_psi_step apart, costs
// (3.2) on the segment between them (positions linear, compliances log-linear in t, W at its
// middle); the cheapest sequence is kept, with equal ends for a cyclic route (periodic ends). Every
// sample lies inside the route's feasible paths, so the seed stays in its class where the slices
// are dense enough that a step cannot skip a pinch; it has no jumps at events, which the midline
// seed (rikc_route_seed, the middle of each feasible path) has where a feasible path's middle
// moves fast (at a C_f apex or a singularity branch).
#include <vector>

#include "arms/planar_3r_vsa/rikc_routes.hpp"
#include "rikc/actuator_map.hpp"

namespace bb::global {

struct RikcRouteDpOptions {
  int slices = 200;          ///< uniform slices on [0, 1] (plus the requested times and those beside every event)
  double psi_step = 0.02;    ///< the psi grid (rad); a feasible path narrower than it: its middle
  /// largest change of psi between consecutive slices (rad), but where none is that small (the
  /// route's feasible path jumps across an event) every step is allowed
  double max_psi_step = 0.5;
  std::vector<double> event_offsets{};  ///< slices this far before and after every event
  void validate() const;
};

struct RikcRouteDpSeed {
  bool found = false;                     ///< false: no finite-cost path on the grid (path empty)
  std::vector<instant::PathSample> path;  ///< from t = 0 to 1, on the task at every sample
  double cost = 0.0;                      ///< the DP's cost of it (the sum of its steps)
};

/// events: the roadmap's event times (rikc_event_times); at_times: times the path must hold a
/// sample at (the deformation's nodes). close: a cyclic route, the last configuration the first
/// plus its whole turns. Not found where no finite-cost path exists on the grid. Throws
/// bb::InvalidInput when the route's feasible path cannot be found at t = 0 or 1 (naming the route).
[[nodiscard]] RikcRouteDpSeed rikc_route_dp_seed(const arms::RikcSelfMotionManifolds& manifolds,
                                                 const rikc::TaskManipulationPath& task, const arms::RikcRoadmap& roadmap,
                                                 const arms::RikcRoute& route, rikc::Criterion criterion, bool close,
                                                 const std::vector<double>& events, const std::vector<double>& at_times,
                                                 const RikcRouteDpOptions& options = {});

/// The same DP on the route's piece [from, to] (0 <= from < to <= 1) with free ends: the cheapest
/// grid path of the route's classes there (a sub-task class's seed of its bound, Steps 2-3: from
/// the cheapest grid path of the class, its deformation reaches the class's minimum where a
/// deformation from the midline stops at a local optimum above it). Slices: options.slices per
/// unit time on the piece, at least `min_slices`; the path interpolated at at_times inside it (psi
/// linear between its slices). Not found where fewer than two slices hold the route's feasible path.
/// Throws bb::InvalidInput unless 0 <= from < to <= 1.
[[nodiscard]] RikcRouteDpSeed rikc_route_dp_piece(const arms::RikcSelfMotionManifolds& manifolds,
                                                  const rikc::TaskManipulationPath& task, const arms::RikcRoadmap& roadmap,
                                                  const arms::RikcRoute& route, rikc::Criterion criterion, double from, double to,
                                                  int min_slices, const std::vector<double>& events,
                                                  const std::vector<double>& at_times, const RikcRouteDpOptions& options = {});

}  // namespace bb::global
