#pragma once
// The multi-start baseline (Sec. 3.7.3): N configurations equally spaced by W-arc length over the
// self-motion manifold(s) of the task start, an instantaneous path (qdot_N = 0, (3.8)) from each,
// each deformed by the same procedure as the bb-algorithm's complete paths; distinct local optima
// are those in different classes (roadmap routes) or of different cost within a class.
#include <limits>
#include <string>
#include <vector>

#include "core/run_control.hpp"
#include "global/solver.hpp"

namespace bb::global {

struct MultistartOptions {
  int seeds = 1000;
  double optimum_tolerance = 1e-3;  ///< relative cost difference of two optima in one class (the deformation's discretisation moves costs by ~1e-4)
  double time_budget = std::numeric_limits<double>::infinity();
  void validate() const;
};

struct MultistartOptimum {
  std::string route;  ///< GlobalProblem::route_text, or "" when the path makes a self-motion cycle
  double cost = 0.0;
  int seeds = 0;      ///< seeds that converged to it
  Samples path;
};

struct MultistartResult {
  double best_cost = std::numeric_limits<double>::infinity();
  Samples best_path;
  std::string best_route;
  int seeds = 0;
  int completed = 0;            ///< instantaneous paths that reached the task end
  int deformed = 0;             ///< of those, deformations that converged
  double initial_cost_min = std::numeric_limits<double>::infinity(), initial_cost_max = 0.0;
  std::vector<double> costs;    ///< the deformed cost of every converged seed, in seed order
  std::vector<MultistartOptimum> distinct_optima;  ///< increasing cost
  double seconds_roadmap = 0, seconds_instantaneous = 0, seconds_deformation = 0, seconds_total = 0;
  bool terminated = false;      ///< the time budget or the termination condition ended it before every seed ran
  [[nodiscard]] const char* stop_reason() const { return terminated ? "time budget" : "all seeds"; }
};

/// Records one converged seed: its cost, a new distinct optimum unless one of the same route lies
/// within `tolerance` (relative) of its cost, and the best so far (both multi-starts).
void record_seed_optimum(MultistartResult& out, const std::string& route, double cost, const Samples& path, double tolerance);

/// roadmap: its nodes at t = 0 give the start manifolds, its routes the classes. control.stop (with
/// ms.time_budget) ends it after the seeds done so far (their deformations stop with it);
/// control.progress hears of every 50th seed.
[[nodiscard]] MultistartResult multistart(const rikc::Problem& problem, const SolveOptions& options,
                                          const MultistartOptions& ms, const RunControl& control = {});

}  // namespace bb::global
