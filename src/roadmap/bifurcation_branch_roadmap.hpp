#pragma once
// The bifurcation branch roadmap (Sec. 3.3, 3.4.3): the sub-task roadmaps of a task concatenated at
// their shared coregular self-motion nodes, as a Boost.Graph directed graph. Layer 0 holds the task
// start node(s), layer k the bifurcation branches of the k-th coregular value, layer K the task end
// node(s); an edge of sub-task k runs from layer k-1 to layer k and is one sub-task homotopy class.
// Every route from layer 0 to layer K is one homotopy class of the complete task (free ends; with
// fixed ends layer 0 and layer K hold one node each). A closed roadmap (periodic ends, Sec. 3.4.3:
// "the start and terminal joint configuration must be in the same coregular self-motion branch")
// admits only the routes that end on the branch they started from.
#include <array>
#include <boost/graph/adjacency_list.hpp>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "roadmap/subtask_roadmap.hpp"

namespace bb::roadmap {

struct RoadmapNode {
  int layer = 0;
  int branch = 0;  ///< global index of the node within its layer
  double t = 0.0;
  std::string name;  ///< "S", "S_a", "3a", "T_b", ...
};

struct RoadmapEdge {
  int subtask = 0;  ///< 0-based: sub-task k joins layers k and k + 1
  int number = 0;   ///< edge number in the sub-task roadmap (Fig. 3.8)
  std::array<int, 2> crossings{};
};

using RoadmapGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::bidirectionalS, RoadmapNode, RoadmapEdge>;
using RoadmapVertex = RoadmapGraph::vertex_descriptor;

/// One sub-task with the maps from its local node labels to the global branches of its layers.
struct SubtaskPlacement {
  SubtaskRoadmap roadmap;
  std::vector<int> start_map;  ///< local start node -> global branch in layer k
  std::vector<int> end_map;    ///< local end node -> global branch in layer k + 1
};

class BifurcationBranchRoadmap {
 public:
  /// layer_times: K + 1 increasing times (0, the coregular values, 1). Throws bb::InvalidInput when
  /// consecutive sub-tasks disagree on the nodes they share or a map is not a permutation.
  BifurcationBranchRoadmap(std::vector<SubtaskPlacement> subtasks, std::vector<double> layer_times);

  [[nodiscard]] const RoadmapGraph& graph() const { return graph_; }
  [[nodiscard]] const std::vector<SubtaskPlacement>& subtasks() const { return subtasks_; }
  [[nodiscard]] int subtask_count() const { return static_cast<int>(subtasks_.size()); }
  [[nodiscard]] int nodes_in_layer(int layer) const { return static_cast<int>(layers_[static_cast<size_t>(layer)].size()); }
  [[nodiscard]] RoadmapVertex vertex(int layer, int branch) const {
    return layers_[static_cast<size_t>(layer)][static_cast<size_t>(branch)];
  }
  [[nodiscard]] const std::vector<double>& layer_times() const { return times_; }

  /// Admit only the closed routes: from branch b of layer 0 to branch end_of_start[b] of layer K
  /// (the same self-motion branch). Throws bb::InvalidInput unless it is a permutation.
  void close(std::vector<int> end_of_start);
  [[nodiscard]] bool closed() const { return !closure_.empty(); }
  /// The end branch of the routes from start branch b (any, -1, when the roadmap is not closed).
  [[nodiscard]] int closure(int b) const { return closure_.empty() ? -1 : closure_[static_cast<size_t>(b)]; }

  /// (3.4): N_H = 2 prod_{k=2}^{K-1} N_h(R_k) in its general form E(R_1) prod_{k=2}^{K} N_h(R_k)
  /// (E: the edges of the first sub-task). Where (3.4) does not apply (a sub-task after the first
  /// with classes per start node that differ, as with a fixed end, or a closed roadmap) its matrix
  /// form: 1^T M_1 ... M_K 1, or the trace of M_1 ... M_K when closed, M_k[i][j] the edges of
  /// sub-task k from branch i to branch j, from the sub-task roadmaps and their label maps. Throws
  /// bb::InvalidInput on overflow of 64 bits.
  [[nodiscard]] std::uint64_t count_classes_by_formula() const;
  /// The number of (closed) routes from layer 0 to layer K, by a traversal of the graph in
  /// topological order.
  [[nodiscard]] std::uint64_t count_classes_by_traversal() const;
  /// Graphviz DOT, layers ranked left to right, edges labelled "number (h_A, h_B)".
  void write_dot(std::ostream& out) const;

 private:
  std::vector<SubtaskPlacement> subtasks_;
  std::vector<double> times_;
  std::vector<std::vector<RoadmapVertex>> layers_;
  std::vector<int> closure_;
  RoadmapGraph graph_;
};

}  // namespace bb::roadmap
