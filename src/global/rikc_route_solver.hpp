#pragma once
// The bifurcation branch algorithm on the 3R-VSA's bb-roadmap (Ch. 4 with Sec. 3.3's Steps 2-5):
// Step 1 is the roadmap of Sec. 4.5 (coregular values, joint-limit bifurcations, the followed
// self-motion paths). Its events (node and C_f times) cut the task into sub-tasks in which no
// feasible self-motion path changes, so a route is a sequence of sub-task classes: the feasible
// path it follows in each sub-task. Steps 2-3: every sub-task class met by a route is deformed with
// free ends on its window (the sub-task less a margin at both events), from the route's own joint
// path (the followed midlines) and from the class's cheapest grid path there (rikc_route_dp_piece,
// with points near the feasible path's bounds); the smaller optimum counts. A route's sub-task
// bound is the sum of its classes' optima (the thesis's: dropping the continuity between windows
// relaxes the problem, and the cost over the margins is >= 0); its window bound the same over
// windows of bound_window consecutive sub-tasks, continuous at the events inside (where a route
// pays for a singularity branch passed at speed). Steps 4-5: the routes in increasing bound, each
// deformed (Sec. 3.6) from its joint path with at least one node in every sub-task, which pins the
// path to the route's feasible paths, until the next bound is no better than the best cost. Then
// the bound repair: every path deformed in its class is a witness, a piece optimum above its cost
// over the piece is lowered to it, and the routes whose repaired bound falls below the best are
// deformed too. Every route with a bound below the best is deformed, so the best is the global
// optimum whenever each of those converged in its class: that is the certificate, as the thesis's,
// modulo each deformation reaching its class's minimum (which the repair checks against every
// path the solve has seen). Results do not depend on the thread count.
#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "arms/planar_3r_vsa/rikc_routes.hpp"
#include "global/rikc_route_dp.hpp"
#include "core/run_control.hpp"
#include "deform/path_deformer.hpp"
#include "feasible/boundary_edge_planner.hpp"
#include "rikc/end_conditions.hpp"

namespace bb::global {

struct RikcSolveOptions {
  /// boundary: free (every route), periodic (the cyclic routes, on a periodic task), or fixed,
  /// fixed_start, fixed_end (the routes whose end feasible self-motion paths hold the fixed
  /// configurations); nodes: the uniform spacing the nodes between events approximate
  deform::DeformOptions deform;
  /// the fixed configurations where deform.boundary holds an end (on the task: rikc::Problem's)
  rikc::EndConditions ends;
  arms::RikcRoadmapOptions roadmap;
  feasible::BoundaryEdgeOptions boundary_edges;
  std::size_t max_routes = 5000;     ///< more routes than this: InvalidInput (naming the count)
  double min_event_gap = 1e-3;       ///< no node between events closer than this (in t)
  double same_optimum = 1e-6;        ///< local optima this close in cost (relative) and winding are one
  int threads = 0;                   ///< deformations in parallel (0: every core); results do not depend on it
  int subtask_nodes = 7;             ///< at least this many nodes per sub-task window
  /// sub-tasks per window of the window bounds (rikc_route_solver.cpp; config bb.route_bound_window):
  /// 3, the default; 1: the sub-task bounds alone, as the thesis, which leave the routes whose cost
  /// lies at their events (a singularity branch passed at speed: costs of 600-4300 against bounds
  /// of 30 on gamma = 10) promising, so that gamma = 8 and 10 are not certified in 400 s
  int bound_window = 3;
  /// taken off every window optimum (relative): the window and the complete deformation refine
  /// their nodes apart, so their costs of one path differ by the discretisation error
  double window_bound_margin = 1e-4;
  double window_margin = 1e-4;       ///< a window stops this short of its events (at most a tenth of its sub-task)
  double route_time_budget = 300.0;  ///< seconds of one complete deformation (then: not converged)
  bool cull = true;                  ///< false: every route deformed, whatever its bound
  /// Step 5's seed of a route: the DP over its feasible paths (rikc_route_dp.hpp; true), the
  /// followed midlines (rikc_route_seed) where that deformation does not converge in class, and the
  /// DP seed at twice the nodes where neither does; false: the midlines only
  bool dp_seed = true;
  RikcRouteDpOptions dp;
  void validate() const;
};

struct RikcRouteOutcome {
  std::string route;
  arms::Elbow elbow = arms::Elbow::kUp;
  bool cyclic = false;
  double lower_bound = 0.0;           ///< the larger of its sub-task bound and its window bound
  double subtask_bound = 0.0;         ///< the sum of its sub-task classes' optima (Steps 2-3, the thesis's)
  bool deformed = false;              ///< false: culled (lower_bound >= the best cost) or terminated first
  double seed_cost = 0.0;             ///< of the spline through the seed's nodes
  double dp_cost = 0.0;               ///< the DP seed's own cost (rikc_route_dp.hpp; 0 without it)
  /// the seed of the deformation reported: "dp", "midline" (dp_seed off, or the DP seed's
  /// deformation did not converge in class and the midline seed's did better), or "dp_fine" (neither
  /// converged in class: the DP seed at twice the nodes, 2 deform.nodes - 1)
  std::string seed;
  double cost = 0.0;
  deform::DeformStatus status = deform::DeformStatus::kNotConverged;
  bool converged = false, stayed_in_class = false;
  std::array<int, 3> turns{0, 0, 0};  ///< whole turns of q_p1..q_p3 from t = 0 to 1 (periodic ends)
  int nodes = 0;
  int iterations = 0;                 ///< the optimiser's, every refinement and re-centring of the deformation reported
  int dense_after_sparse = 0;         ///< of its optimiser runs, those that continued in the dense form (deform::DeformationForm)
  double max_limit_violation = 0.0;   ///< of the deformed path between its nodes (deform::DeformOutcome)
  double seconds = 0.0;
  std::string message;
  std::vector<instant::PathSample> path;  ///< the deformed path (dense mesh)
};

struct RikcLocalOptimum {
  double cost = 0.0;
  arms::Elbow elbow = arms::Elbow::kUp;
  std::array<int, 3> turns{0, 0, 0};
  std::vector<int> routes;  ///< indices into RikcSolveResult::routes that deformed to it
};

struct RikcSolveResult {
  int coregular_values = 0, roadmap_nodes = 0, roadmap_edges = 0;
  std::vector<std::string> roadmap_inconsistencies;
  std::vector<double> event_times;
  int unpinned_event_gaps = 0;       ///< consecutive events closer than min_event_gap (no node between)
  int subtask_classes = 0;           ///< distinct (window, feasible path) pairs of the routes
  int subtask_failures = 0;          ///< their deformations that did not converge in class (bound 0 there)
  int window_bounds = 0;             ///< distinct windows of bound_window sub-tasks deformed for the window bounds
  int window_failures = 0;           ///< of them, not converged in class (their sub-tasks' sum stands)
  std::vector<RikcRouteOutcome> routes;  ///< increasing lower bound
  long promising = 0;                ///< routes with lower_bound < best_cost: every one deformed
  std::vector<RikcLocalOptimum> local_optima;  ///< increasing cost
  int best = -1;                               ///< route
  double best_cost = 0.0;
  std::array<int, 2> best_by_elbow{-1, -1};    ///< route per elbow pose
  long not_converged = 0, left_class = 0;        ///< of the promising routes
  /// routes whose optimum lies below the bound they were deformed with (a sub-task or window
  /// optimum that was not its class's minimum: the bound repair lowers it)
  long bound_violations = 0;
  int bound_repairs = 0;             ///< sub-task and window optima lowered to a witness's cost over their piece (the bound repair)
  int deepened_repairs = 0;          ///< of those, lowered further by a deformation from the witness's path
  long repaired_routes = 0;          ///< routes deformed because the bound repair took their bound below the best
  bool terminated = false;                     ///< the termination condition stopped it: routes not deformed
  /// the smallest lower bound of the promising routes without a converged deformation in class
  double lower_bound_not_deformed = std::numeric_limits<double>::infinity();
  double gap = 0.0;                  ///< best_cost - lower_bound_not_deformed (<= 0: certified)
  /// every promising route deformed and converged in its class: best_cost is the global optimum
  bool certified = false;
  double seconds = 0.0, roadmap_seconds = 0.0, subtask_seconds = 0.0, window_seconds = 0.0, deform_seconds = 0.0;
};

/// The global optimum of a 3R-VSA compliance task (particle_planar with compliance, dexterous).
/// Throws bb::InvalidInput for options out of range, periodic ends on a task that does not return
/// to its start, a fixed end without its configuration or off every feasible self-motion path, or
/// more routes than max_routes.
[[nodiscard]] RikcSolveResult rikc_solve(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                                         const RikcSolveOptions& options, const RunControl& control = {});

/// The deformation nodes of a route solve: t = 0, t = 1, and in every gap between consecutive
/// events wider than min_gap max(1, round(gap (nodes - 1))) nodes spaced evenly inside it.
[[nodiscard]] std::vector<double> rikc_node_times(const std::vector<double>& events, int nodes, double min_gap);

}  // namespace bb::global
