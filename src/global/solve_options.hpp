#pragma once
// The options of the bifurcation branch algorithm (the `bb` section of a config, docs/config.md).
#include <limits>
#include <optional>
#include <string>

#include "global/dp_options.hpp"
#include "global/subtask_classes.hpp"
#include "rikc/problem.hpp"

namespace bb::global {

/// The criterion and the end conditions are the problem's (rikc::Problem), not options:
/// for_problem() writes them into the module options (deform, roadmap) where those carry copies.
struct SolveOptions {
  roadmap::RoadmapOptions roadmap;
  SubtaskSearchOptions subtask;
  deform::DeformOptions deform;          ///< of complete paths (nodes: at least 4 per sub-task)
  int complete_nodes_per_subtask = 12;   ///< Step 5 nodes in each sub-task, at least (Sec. 3.6 step 1)
  int initial_paths_per_class = 1;       ///< Step 5 initial paths per route: every optimum rejoined, then Step 4's joins (parities, second-best optima)
  /// Further initial paths (the next variants) for a route none of whose deformations converged in
  /// its class yet, before it counts as unsearched (classes that wrap in a short sub-task next to a
  /// fixed end often leave their class from the first)
  int retry_initial_paths = 3;
  /// A complete deformation or window that slipped into another class (without touching the
  /// boundary between them) deformed again on twice complete_nodes_per_subtask
  bool redeform_slips = true;
  /// Step 5's complete deformations and window bounds give a node at a complete node time (a
  /// midpoint between two, a dense node time) the whole component of its self-motion manifold,
  /// traced once per solve from the Step 2-3 paths (selfmotion::SelfMotionAtlas): no +-s bound, no
  /// re-centring. false: every node traced +-s as Sec. 3.6 (and Steps 2-3 always)
  bool whole_node_paths = true;
  double optimum_tolerance = 1e-3;       ///< relative cost difference of two complete optima in one class (discretisation moves costs by ~1e-4)
  double join_fraction = 0.1;            ///< of a sub-task, replaced around each coregular time by a join
  double time_budget = std::numeric_limits<double>::infinity();  ///< seconds for the whole solve
  long max_deformed_classes = 0;         ///< 0: no limit
  /// Before Step 5, deform the instantaneous paths from this many equally spaced start configurations
  /// and use the best as the first upper bound (0: start from the cheapest route, as the thesis)
  int prime_upper_bound = 4;
  /// Before Step 5, also run the DP baseline (free ends; its grid: `dp`, the config's dp section)
  /// and take its deformed path as an upper bound: every window bound and route is then compared
  /// with a near-final best cost from the start, and a class Step 4 cannot build an initial path
  /// for may still hold the best path found
  bool prime_with_dp = true;
  DpOptions dp;
  bool cull = true;                      ///< false: deform every class (all local optima of a small task)
  /// The 3R-VSA route solve (rikc_route_solver.hpp): Step 5 seeds a route with the DP over its
  /// feasible self-motion paths, the midlines where that does not converge (false: the midlines only)
  bool route_dp_seed = true;
  /// The 3R-VSA route solve's window bounds (rikc_route_solver.hpp): sub-tasks per window (3, the
  /// default; 1: the sub-task bounds alone, as the thesis). They certify the gamma = 8 and 10 cranks
  /// that the sub-task bounds alone cannot (docs/reproduction.md, Ch. 4)
  int route_bound_window = 3;
  /// Sub-tasks per window of the window bounds (global/window_bounds.hpp, our addition) that cull the
  /// routes taken from the queue; 1: the sub-task bounds alone (the thesis)
  int bound_window = 3;
  long max_counted_routes = 10000000;    ///< routes enumerated to count the promising classes
  double progress_interval = 2.0;        ///< seconds between Step 5's progress reports
  /// Threads of Steps 2-3 (one sub-task each at a time); 0: every core. The results are identical
  /// at any count (each sub-task's classes depend on that sub-task alone).
  int threads = 0;
  void validate() const;
};

/// `options` with the problem's criterion and boundary in its deformation and roadmap options: the
/// one place where they flow from the problem into the modules' option structs.
[[nodiscard]] SolveOptions for_problem(const SolveOptions& options, const rikc::Problem& problem);
/// for_problem() for a planner of free ends only (the baselines), validated; throws bb::InvalidInput
/// naming deform.boundary for other ends.
[[nodiscard]] SolveOptions free_end_options(const SolveOptions& options, const rikc::Problem& problem, const std::string& planner);

}  // namespace bb::global
