#pragma once
// Steps 2 and 3 of the bb-algorithm (Sec. 3.3): initial joint paths for every sub-task homotopy
// class, and their deformation with free ends into the locally optimal sub-task paths whose costs
// bound every complete class from below.
//
// Step 2 samples each bb-node's self-motion path (`samples_per_node` points, two of them
// `bound_offset` of its length from the bounds of an open path, equally spaced on a closed one) and
// joins start and end samples with the bi-directional planner (Sec. 3.5), directly or through
// intermediate points on the singularity connection paths (Sec. 3.5.2), with the end lifted by
// whole self-motion cycles; a sub-task with a free regular end is seeded by instantaneous paths
// from the other end's samples. A fixed task end has one sample, its configuration. Each path is classified by its end nodes and signed crossings.
#include <algorithm>
#include <limits>
#include <vector>

#include "global/global_problem.hpp"
#include "deform/path_deformer.hpp"
#include "instant/bidirectional_planner.hpp"

namespace bb::global {

struct SubtaskOptimum {
  Samples path;  ///< task time, over the sub-task
  double cost = 0.0;
};

struct SubtaskClassData {
  roadmap::SubtaskClass key;
  RoadmapEdge edge;
  std::vector<Samples> seeds;
  std::vector<SubtaskOptimum> optima;  ///< distinct local optima, increasing cost
  bool left = false;                   ///< a Step 3 deformation of one of its seeds ended in another class
  /// The cheapest deformation that converged on the boundary of the class: a node on a singular
  /// configuration (the pinch of a bifurcation branch), the path classified in the class. A local minimum over the class's closure, so (like an interior optimum) a
  /// bound of the class; infinity when there is none.
  double closure_bound = std::numeric_limits<double>::infinity();
  /// The cheapest local minimum found in the closure: the cheapest interior optimum, or a boundary
  /// one below it (the class's paths come arbitrarily close to it); 0 without an interior optimum.
  [[nodiscard]] double lower_bound() const { return optima.empty() ? 0.0 : std::min(optima.front().cost, closure_bound); }
};

struct SubtaskSearchOptions {
  int samples_per_node = 3;
  double bound_offset = 0.05;   ///< fraction of an open node path's length between a sample and its bound
  int seeds_per_class = 3;
  int nodes = 31;               ///< nodes of a sub-task deformation (fewer let nodes near a pinch slip across it)
  double optimum_tolerance = 1e-6;  ///< relative cost difference below which two optima of a class are one
  double optimum_distance = 1e-2;   ///< ... or when their paths are this close (joint space)
  /// Step 3 deforms the first seed of every class, then the other seeds only of the classes whose
  /// optimum costs at most this times the sub-task's cheapest (the others cannot enter a promising route)
  double extra_seed_factor = 10.0;
  /// The nodes' +-s self-motion paths cut from one trace of each component at each node time (a
  /// self-motion atlas of the sub-task, seeded by its classes' seeds; SelfMotionPath::around), not
  /// traced per node and deformation; re-centrings cut anew. False (the default): each traced
  /// (Sec. 3.6). Off by default: a deformation ending on a bifurcation point lies on its class's
  /// boundary, and whether its path classifies into the class turns on the node paths' 1e-7
  /// differences (ch3_four_crossings_fixed: promising 16 -> 40; docs/performance.md, session 26).
  bool node_pieces = false;
  void validate() const;
};

struct SubtaskSearchStats {
  long attempts = 0;        ///< planner runs of Step 2
  long seeds = 0;           ///< paths kept as seeds
  long cycles = 0;          ///< paths in a class with a self-motion cycle (not a roadmap edge)
  long deformations = 0;    ///< Step 3 deformations
  long left_class = 0;      ///< deformations that ended in another class or on its boundary (no optimum)
  long at_boundary = 0;     ///< ... of them on the boundary of their own class (a closure bound)
  long not_converged = 0;
  double seed_seconds = 0.0, deform_seconds = 0.0;
};

/// A path over coregular sub-task k from qa (at t0) to qb (at t1) in the class with net crossings
/// `crossings`, by a sweep over the solution surface: free instantaneous paths leave qa and reach
/// qb over the first and last `end_fraction` of the sub-task; in between, intermediate
/// configurations at evenly spaced times sweep the circle coordinate of the self-motion manifold
/// (0 at connection path A, pi at B, increasing with the orientation of the crossing count) from
/// where the first free path arrives to where the last one leaves, lifted by the whole turns the
/// class asks for; consecutive ones are joined by the bi-directional planner. nullopt when the
/// class does not join these ends or a connection does not meet.
[[nodiscard]] std::optional<Samples> sweep_subtask(GlobalProblem& problem, int k, const JointVector& qa,
                                                   const JointVector& qb, const std::array<int, 2>& crossings,
                                                   double end_fraction = 0.1);
/// The self-motion arc length (W-metric, the node paths' parameter) that sweep_subtask from each
/// qa[i] to each qb[j] in the class with `crossings` would sweep between its free end paths, whole
/// turns included, measured on the circle at the first end path's time; infinity where that sweep
/// would fail (an end path missing, the ends on different cylinders, no turns make the crossings).
/// Cheap: two free end paths per configuration and the circles, no bi-directional connections.
[[nodiscard]] std::vector<std::vector<double>> sweep_arcs(GlobalProblem& problem, int k, const std::vector<JointVector>& qa,
                                                          const std::vector<JointVector>& qb,
                                                          const std::array<int, 2>& crossings, double end_fraction = 0.1);
/// n sample configurations of a node's self-motion path: equally spaced on a closed one, from
/// `offset` of its length off either bound on an open one (the middle for n = 1).
[[nodiscard]] std::vector<JointVector> node_samples(const selfmotion::SelfMotionPath& path, int n, double offset);
/// An instantaneous path from (t_from, q) to t_to (either direction), samples in increasing time.
[[nodiscard]] std::optional<Samples> free_path(GlobalProblem& problem, double t_from, const JointVector& q, double t_to);

/// Step 2 for sub-task k: the classes found, each with up to seeds_per_class seeds.
[[nodiscard]] std::vector<SubtaskClassData> seed_subtask(GlobalProblem& problem, int k, const SubtaskSearchOptions& options,
                                                         SubtaskSearchStats& stats);
/// Step 3 for sub-task k: every seed deformed with free ends, but a fixed task end stays (deform: the options of the
/// deformation; its boundary, nodes and required times are set here).
void deform_subtask(GlobalProblem& problem, int k, std::vector<SubtaskClassData>& classes,
                    const SubtaskSearchOptions& options, const deform::DeformOptions& deform, SubtaskSearchStats& stats);

}  // namespace bb::global
