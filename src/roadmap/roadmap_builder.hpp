#pragma once
// Step 1 of the bb-algorithm (Sec. 3.3, 3.4.5): the coregular values along the task by the arm's
// geometric conditions, the sub-tasks between them with the W-sheet and manifold count of each,
// the self-motion paths of every bb-node (the bifurcation branches of each coregular self-motion,
// the regular manifolds at free task ends), and the bb-roadmap. The local node labels of each
// sub-task roadmap are matched to the traced branches numerically: near each end of a coregular
// sub-task the manifold through connection path A is traced and its arc from A matched to the
// nearest branch; near a regular end an instantaneous path carries each manifold to the branch it
// joins. Also the classification of a joint path into a sub-task homotopy class.
//
// Boundary conditions (Sec. 3.2.2): free ends give the regular manifolds at the task ends as nodes;
// a fixed end gives the one node of its configuration (subtask_roadmap.hpp); periodic ends need the
// task shifted to start and end on a coregular value (bb::global::solve does that), so that every
// sub-task is R^{C_w} and the routes are the closed ones, from a branch back to the same branch.
#include <memory>
#include <optional>
#include <vector>

#include "roadmap/bifurcation_branch_roadmap.hpp"
#include "roadmap/bifurcation_model.hpp"
#include "roadmap/connection_crossings.hpp"
#include "selfmotion/manifold_search.hpp"
#include "selfmotion/self_motion_tracer.hpp"

namespace bb::roadmap {

struct RoadmapOptions {
  rikc::Criterion criterion = rikc::Criterion::kActuatorVelocity;
  selfmotion::ManifoldSearchOptions search{.seeds = 256};
  double label_offset = 0.01;  ///< fraction of a sub-task's duration at which its ends' labels are matched
  /// Fixed ends (3.2): the start and end configurations, on the task's end points.
  std::optional<JointVector> fixed_start, fixed_end;
  /// Periodic ends (3.3): >= 0 when the task is a cycle that starts and ends on this coregular
  /// condition of the model; the roadmap is closed (routes return to their start branch).
  int closed_on_condition = -1;
  void validate() const;
};

struct Subtask {
  double t0 = 0.0, t1 = 1.0;
  int sheet = 0;
  int start_condition = -1, end_condition = -1;  ///< coregular condition at each end, -1 for a regular task end
  SubtaskKind kind = SubtaskKind::kWhole;
  bool fixed_start = false, fixed_end = false;  ///< a fixed task end
  /// Classes told apart by crossings of the connection paths: between coregular values or from a fixed end.
  [[nodiscard]] bool counts_crossings() const { return kind == SubtaskKind::kCoregular || fixed_start || fixed_end; }
};

struct Roadmap {
  /// false: the termination condition stopped the construction (the nodes of the first layers only,
  /// no graph); nothing else may be used then
  bool complete = true;
  std::vector<CoregularValue> coregular_values;
  std::vector<Subtask> subtasks;
  std::unique_ptr<BifurcationBranchRoadmap> graph;
  /// The self-motion paths of the nodes: [layer][global branch].
  std::vector<std::vector<selfmotion::SelfMotionPath>> node_paths;
  /// The singular configuration of each coregular layer (empty at regular task ends).
  std::vector<JointVector> singular_configurations;
  std::optional<JointVector> fixed_start, fixed_end;  ///< the fixed end configurations, if any
};

/// Throws bb::InvalidInput when a sub-task needs what the model cannot give (a coregular sub-task in
/// a W-sheet without connection paths), when the nodes found disagree with the model (manifold
/// counts, two branches per coregular self-motion), or when the labels cannot be matched. `stop` is
/// polled at every layer and every node trace: when it fires the result is incomplete (complete = false).
[[nodiscard]] Roadmap build_roadmap(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                                    const BifurcationModel& model, const RoadmapOptions& options = {},
                                    const TerminationCondition& stop = {});

/// The sub-task homotopy class of a joint path over sub-task k: its end nodes (global branches,
/// the nearest node path), net crossings, and the roadmap edge, if it is one without a cycle.
struct SubtaskClass {
  int from = -1, to = -1;
  std::array<int, 2> crossings{};
  int edge_number = -1;  ///< in the sub-task roadmap; -1: not an edge (a self-motion cycle)
  double start_distance = 0.0, end_distance = 0.0;  ///< from the node paths
  [[nodiscard]] bool operator==(const SubtaskClass& o) const {
    return from == o.from && to == o.to && crossings == o.crossings;
  }
};
[[nodiscard]] SubtaskClass classify_subtask_path(const Roadmap& roadmap, int k, const BifurcationModel& model,
                                                 const rikc::TaskManipulationPath& task,
                                                 selfmotion::SelfMotionTracer& tracer,
                                                 const std::vector<instant::PathSample>& samples);

/// The global branch of a layer whose node path is nearest to q, and the distance.
[[nodiscard]] int nearest_node(const Roadmap& roadmap, int layer, const JointVector& q, double* distance = nullptr);

}  // namespace bb::roadmap
