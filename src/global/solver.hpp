#pragma once
// The bifurcation branch algorithm (Sec. 3.3) for one degree of redundancy and free task ends:
//  1 the bb-roadmap (src/roadmap);
//  2 initial paths of every sub-task homotopy class between sampled node configurations;
//  3 their deformation with free ends: sub-task optima, whose costs summed along a route bound the
//    route's complete class from below;
//  4 complete initial paths: the optima of every other sub-task joined by the bi-directional
//    planner within the route's classes (Sec. 3.5.3);
//  5 routes taken best-first by lower bound (RouteQueue), each bounded again by its window bounds
//    (global/window_bounds.hpp, our addition) and, unless that culls it, deformed into a locally
//    optimal complete path; the best cost so far is the upper bound and every class whose lower
//    bound reaches it is culled. The result certifies optimality when the smallest lower bound of
//    the classes not deformed is not below the best cost (gap <= 0).
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/run_control.hpp"
#include "global/boundary_task.hpp"
#include "global/solve_options.hpp"

namespace bb::global {

struct LocalOptimum {
  std::string route;        ///< GlobalProblem::route_text
  std::vector<int> edges;   ///< edge number of each sub-task
  double cost = 0.0;
  double lower_bound = 0.0; ///< of its class
  Samples path;
};

struct SubtaskReport {
  std::string label;
  double t0 = 0.0, t1 = 0.0;
  int classes = 0;          ///< roadmap edges of the sub-task
  int seeded = 0;           ///< classes with an initial path
  int with_optimum = 0;     ///< classes with a sub-task optimum
  int optima = 0;           ///< distinct sub-task optima, all classes
  double best = 0.0;        ///< cheapest sub-task optimum
};

struct StepSeconds {
  double roadmap = 0, seeds = 0, subtask_deformation = 0, window_bounds = 0, join = 0, deformation = 0, priming_dp = 0, bound_repair = 0,
         total = 0;
};

/// Why a solve ended.
enum class SolveStop {
  kCulled,              ///< every class left has a lower bound at or above the best cost
  kExhausted,           ///< every class was taken from the queue
  kTerminated,          ///< the time budget or the caller's termination condition: a partial result
  kMaxDeformedClasses,  ///< bb.max_deformed_classes
};
/// The stop as summary.json's stop_reason writes it.
[[nodiscard]] const char* to_string(SolveStop stop);

struct SolveResult {
  SolveStop stop = SolveStop::kCulled;
  /// Where the solve stopped when terminated ("step 1", "steps 2-3", "step 5"); "" otherwise.
  std::string terminated_in;
  double best_cost = std::numeric_limits<double>::infinity();
  /// Periodic ends: the time of the task where the shifted task the roadmap was built on starts;
  /// sub-task times and routes are the shifted task's, paths are in the task's own time.
  double time_shift = 0.0;
  Samples best_path;
  std::string best_route;
  std::uint64_t homotopy_classes = 0;            ///< by (3.4)
  std::uint64_t homotopy_classes_traversal = 0;  ///< by traversal of the roadmap
  std::uint64_t promising_classes = 0;           ///< sub-task bound (the thesis's) below the best cost
  std::uint64_t promising_after_window_bounds = 0;  ///< ... and window bound too (routes never taken: their sub-task bound)
  bool promising_counted = true;                 ///< false when max_counted_routes stopped the count
  long deformed_classes = 0;
  long complete_deformations = 0;
  long initial_path_failures = 0;                ///< Step 4 could not build a path in the class
  long left_class = 0;                           ///< complete deformations that ended in another class or on its boundary
  long slips_redeformed = 0;                     ///< complete deformations that slipped into another class, deformed again on twice the nodes
  /// Step 5 at two or more threads: first complete deformations started ahead of their class's
  /// commit, on another thread; discarded: the best cost fell before the commit, which culled the
  /// class, or Step 5 stopped first (wasted work; the result is the same at any thread count).
  long deformations_ahead = 0, deformations_ahead_discarded = 0;
  /// bb.whole_node_paths: node paths handed out from a component traced before, components traced
  /// (once each), paths traced for a node on no Step 2-3 path's component (selfmotion::SelfMotionAtlas)
  long whole_node_paths_served = 0, whole_node_path_components = 0, whole_node_paths_unseeded = 0;
  /// The bound repair (Step 5): every local optimum is a witness of its class; a sub-task or window
  /// bound more than 1e-3 above a witness's cost over its piece falls to that cost, or to the
  /// deformation from the witness's piece where that is lower (deepened), and Step 5 runs again on
  /// the repaired bounds (repair_rounds). worst_bound_violation: the largest 1 - cost / bound.
  int bound_repairs = 0, deepened_repairs = 0, repair_rounds = 0;
  double worst_bound_violation = 0.0;
  long left_at_boundary = 0;                     ///< ... of them on its boundary: a local minimum of its closure, the class's bound
  long unsearched_classes = 0;                   ///< taken from the queue but no deformation converged in them (kept in lower_bound)
  struct UnsearchedClass {
    std::string route;
    double lower_bound = 0.0;
    std::string reason;  ///< "on its boundary" (lower_bound: its closure's local minimum), "left its class" (some deformation did), "not converged" or "no initial path"
  };
  std::vector<UnsearchedClass> unsearched;       ///< the first 100 of them
  long culled_by_window_bounds = 0;              ///< classes taken from the queue and culled by their window bound
  long window_bounds_computed = 0, window_bounds_failed = 0;  ///< window optima (failed: the sum of the singles stands)
  long window_bounds_lowered_by_least_travel = 0;  ///< ... whose optimum only the least-travel chain found (lower)
  /// The smallest lower bound of the classes not searched: left in the queue or taken without a
  /// converged deformation (their initial path failed or every deformation left the class).
  double lower_bound_not_deformed = std::numeric_limits<double>::infinity();
  double gap = 0.0;                              ///< best_cost - lower_bound_not_deformed
  bool certified = false;                        ///< gap <= 0: no class left can beat best_cost
  /// The same certificate without the unsearched classes whose every deformation converged outside
  /// them ("left its class"): a class without an interior local minimum has its infimum on its
  /// boundary, in the closure of a class the certificate keeps (docs/reproduction.md, "Boundary
  /// conditions"). Weaker than `certified`: it takes the deformations' exits as that evidence.
  double lower_bound_without_left = std::numeric_limits<double>::infinity();
  bool certified_without_left = false;
  std::vector<LocalOptimum> local_optima;        ///< distinct, increasing cost
  std::vector<SubtaskReport> subtasks;
  SubtaskSearchStats subtask_stats;
  StepSeconds seconds;
};

/// Throws bb::InvalidInput for options out of range, ends the task cannot have (boundary_task), and
/// whatever the roadmap cannot handle. control.stop (with options.time_budget) ends it early with a
/// labelled partial result (stop kTerminated: the best path so far and the bounds as they are; the
/// certificate only if it holds); control.progress receives one event per sub-task of Steps 2-3,
/// the priming, and Step 5 every progress_interval seconds.
/// The arm's bifurcation model comes from the arm factory (arms/arm_factory.hpp).
[[nodiscard]] SolveResult solve(const rikc::Problem& problem, const SolveOptions& options = {}, const RunControl& control = {});
/// The same with a bifurcation model of the caller's.
[[nodiscard]] SolveResult solve(const rikc::Problem& problem, const roadmap::BifurcationModel& model,
                                const SolveOptions& options = {}, const RunControl& control = {});

/// The deformation options for complete paths (shared with the baselines): node times uniform
/// within each sub-task, the coregular times among them, at least nodes_per_subtask per sub-task
/// and base.nodes over the whole task in proportion to the durations.
[[nodiscard]] deform::DeformOptions complete_deform_options(const deform::DeformOptions& base,
                                                            const roadmap::Roadmap& roadmap, int nodes_per_subtask);

}  // namespace bb::global
