#pragma once
// The path deformation procedure of Sec. 3.6 around the reduced problem (3.13): discretise an
// initial joint path into k nodes, trace a bounded self-motion path through each (bounds: limits,
// bifurcation points or the prescribed arc length s), optimise, re-centre the self-motion paths
// where the optimum touches +-s, check the task error (3.14) on a mesh 20 times denser than the
// nodes, and refine (double the nodes) until it is below its threshold.
#include <string>
#include <vector>

#include "deform/ipopt_deformation.hpp"
#include "deform/optimizer.hpp"
#include "instant/instantaneous_planner.hpp"
#include "rikc/task_manipulation_path.hpp"
#include "selfmotion/self_motion_atlas.hpp"

namespace bb::deform {


struct DeformOptions {
  rikc::Criterion criterion = rikc::Criterion::kActuatorVelocity;
  PathBoundary boundary = PathBoundary::kFree;
  int nodes = 21;                       ///< initial k (uniform in t)
  std::vector<double> required_times;   ///< node times added to the uniform ones: bifurcation-branch crossings
  /// Explicit initial node times (increasing, from 0 to 1); when given they replace `nodes` and
  /// `required_times` (the bb-algorithm places nodes per sub-task).
  std::vector<double> node_times;
  double arc_half_width = 1.0;          ///< s: each node's self-motion path spans at most [-s, s]
  /// A round that may re-centre (two re-centrings left or more) stops as soon as an iterate comes
  /// this close (W arc length, at most s / 2) to a +-s bound, and re-centres there: an optimum
  /// touching +-s is re-centred anyway, and converging onto it first took 62% of those rounds' Ipopt
  /// iterations on ch3_general (docs/performance.md, session 25). 0: every round converges first
  /// (Ipopt only; NLopt's rounds always do; the bb-algorithm's Step 3 sets 0).
  double recentre_within = 1e-3;
  /// The joint compliances' spline (VSA arms; spline_coordinates.hpp): in log q_c it stays inside
  /// q_c > 0 between the nodes, which the spline in q_c of Sec. 3.6 does not where the feasible set
  /// pinches (the C_f apexes of Ch. 4).
  ComplianceSpline compliance_spline = ComplianceSpline::kLog;
  double task_error_threshold = 1e-9;   ///< of (3.14), the integral of |x - f(q)|^2 (thesis: 1e-9)
  int max_refinements = 4;              ///< doublings of the nodes
  int max_recentrings = 8;
  Optimizer optimizer = Optimizer::kIpopt;
  IpoptOptions ipopt;
  /// Where set (the caller keeps it alive), a node on one of its points gets the whole component of
  /// its self-motion manifold as its path (closed, or open between limits and singularities: no +-s
  /// bound, never re-centred), from the atlas's one trace of it; the other nodes are traced +-s as
  /// above (self_motion_atlas.hpp). The bb-algorithm's Step 5 sets it at its complete node times.
  const selfmotion::SelfMotionAtlas* atlas = nullptr;
  /// With an atlas and false, a node on one of its points gets the piece +-s of its component
  /// (SelfMotionPath::around) instead of the whole: the +-s path of Sec. 3.6 without a trace, and
  /// its re-centrings cut from the same component (the bb-algorithm's Step 3).
  bool atlas_whole = true;
  void validate() const;
};

/// How a deformation ended. Only kConverged is a local optimum of the class; the others still
/// return the path as far as it got (the last iterate) where there is one.
enum class DeformStatus {
  kConverged,       ///< the optimiser converged (and the task error met its threshold or the refinements ran out)
  kNotConverged,    ///< the optimiser stopped without converging (iterations, restoration failure)
  kNodeOffTask,     ///< a node of the initial path or of a refinement could not be projected onto the task
  kNodeSingular,    ///< a node's self-motion path could not be traced (a singular node)
  kTerminated,      ///< the termination condition stopped it; path: the last iterate
};
[[nodiscard]] const char* to_string(DeformStatus status);
/// False when the deformation stopped before its optimiser ran (a node off the task or singular).
[[nodiscard]] inline bool reached_optimiser(DeformStatus status) {
  return status != DeformStatus::kNodeOffTask && status != DeformStatus::kNodeSingular;
}

struct DeformOutcome {
  DeformStatus status = DeformStatus::kNotConverged;
  std::string message;                    ///< why not kConverged, naming the node where it applies
  std::vector<instant::PathSample> path;  ///< the deformed path on the dense mesh
  std::vector<instant::PathSample> node_configurations;  ///< its nodes
  double cost_initial = 0.0;              ///< of the spline through the initial nodes
  double cost = 0.0;
  int iterations = 0;                     ///< optimiser iterations, all restarts
  /// optimiser runs of form kAuto whose sparse solve crawled and continued dense (DeformationForm)
  int dense_after_sparse = 0;
  int nodes = 0;
  double task_error = 0.0;                ///< (3.14) on the dense mesh
  double max_task_error = 0.0;            ///< max |x(t) - f(q(t))| on the dense mesh
  /// max over the dense mesh of how far a coordinate leaves its limits (0: inside). The nodes keep
  /// their limits; the spline between them is not constrained (Sec. 3.6), and where a feasible set
  /// pinches between two nodes (a C_f apex of Ch. 4) it can pass outside.
  double max_limit_violation = 0.0;
  bool converged = false;
  std::vector<double> nodes_at_bound;     ///< times of nodes on a limit or bifurcation bound
  int recentrings = 0;
  int refinements = 0;
  double min_relative_singular = 0.0;     ///< along the deformed path (a bifurcation passed close by when tiny)
  /// The class guard: no node ended on a bifurcation (singularity) bound of its self-motion path,
  /// and the spline between the nodes passes no singular configuration (sigma_min / sigma_max of J
  /// stays above 1e-5 on the dense mesh). The nodes cannot leave their self-motion paths, so a
  /// path that passes both checks crossed no bifurcation branch it did not cross before.
  bool stayed_in_class = true;
  /// A node ended on a singularity bound of its self-motion path: the optimum lies on the boundary
  /// of the class (the closure's local minimum when the path is still classified in the class).
  bool at_singularity = false;
  double seconds = 0.0;
  double optimizer_seconds = 0.0;         ///< of `seconds`, inside the optimiser (the rest: tracing, meshes)
  std::string optimizer_status;           ///< the optimiser's own return status, as text
};

/// Step 1 of Sec. 3.6: `nodes` uniform node times (each required time replaces the nearest inner
/// one) and the initial path's configurations at them, projected onto the task (one row per node).
struct PathNodes {
  std::vector<double> times;
  Eigen::MatrixXd configurations;
  bool projected = true;   ///< false: a node could not be projected onto the task (message says which)
  std::string message;
};
[[nodiscard]] PathNodes discretise_initial_path(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                                                const std::vector<instant::PathSample>& initial, int nodes,
                                                const std::vector<double>& required_times = {});

/// Deforms `initial` (samples with t from 0 to 1 realising the task) into a locally optimal path in
/// its homotopy class. Throws bb::InvalidInput for misuse (options out of range, an initial path
/// that does not span [0, 1], periodic ends on a path that is not cyclic); every numerical outcome
/// is the status of the result. `stop` ends it early (kTerminated, the last iterate as the path).
/// The same at explicit node times (increasing, the first 0 and the last 1).
[[nodiscard]] PathNodes discretise_initial_path_at(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                                                   const std::vector<instant::PathSample>& initial, std::vector<double> times);

[[nodiscard]] DeformOutcome deform_path(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                                        const std::vector<instant::PathSample>& initial, const DeformOptions& options = {},
                                        const TerminationCondition& stop = {});

}  // namespace bb::deform
