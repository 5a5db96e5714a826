#pragma once
// Sub-task bifurcation branch roadmaps (Fig. 3.8, Tables 3.1-3.2) for W-sheets with one or two
// closed self-motion manifolds. A sub-task runs between two consecutive coregular values (kind C),
// from the task start to the first one (S), from the last one to the task end (T), or over the
// whole task when it crosses none (W). Its start and end nodes are, in local labels, the regular
// manifolds at a task end or the two bifurcation branches of a coregular self-motion; each edge is
// one sub-task homotopy class without a self-motion cycle, identified by its end nodes and the net
// signed crossings (h_A, h_B) of the singularity connection paths A and B (Sec. 3.4.2).
//
// Sign convention: a crossing counts +1 when the joint path crosses in the positive orientation of
// the self-motion (the null vector with det[J W^-1/2; n^T] > 0), and in a C1 sub-task local branch 0
// is the arc of the pinched manifold that runs from A to B in that orientation. With it Table 3.2
// reads: from branch 0 direct (0,0), (1,1) and (-1,-1) back to branch 0, (0,1) and (-1,0) to
// branch 1; from branch 1 the same with (1,0) and (0,-1) to branch 0 (the thesis's A+/B- names
// differ only by the choice of orientation).
//
// A fixed task end (3.2) is a point, not a manifold: its sub-task's classes are told apart by their
// crossings, as between coregular values. The point lies on one arc of its manifold between A and B
// (w = 1) or on the manifold of A or of B (w = 2), which plays the part of local branch 0 or 1, so
// the sub-task's roadmap is R^{C_w} restricted to the edges from (or to) that label.
#include <array>
#include <string>
#include <vector>

namespace bb::roadmap {

enum class SubtaskKind { kStart, kTerminal, kCoregular, kWhole };

struct SubtaskEdge {
  int from = 0;                  ///< local start node
  int to = 0;                    ///< local end node
  std::array<int, 2> crossings{};  ///< net signed crossings (h_A, h_B)
  int number = 0;                ///< the edge number of Fig. 3.8 / Tables 3.1-3.2 (from 1)
};

struct SubtaskRoadmap {
  SubtaskKind kind = SubtaskKind::kWhole;
  int manifolds = 1;  ///< w: self-motion manifolds of the sub-task's W-sheet
  int start_nodes = 1, end_nodes = 1;
  std::vector<SubtaskEdge> edges;
  bool fixed_start = false, fixed_end = false;  ///< a fixed task end: one node, the given configuration
  /// "S1", "C2", "T1", "W2" (R^{S_1} ...); a fixed end adds "(q0)", "(qf)" or "(q0,qf)".
  [[nodiscard]] std::string label() const;
  /// The homotopy classes (edges) from each start node.
  [[nodiscard]] std::vector<int> classes_per_node() const;
  /// Whether every start node has as many classes (N_h is defined; a fixed end can break it).
  [[nodiscard]] bool symmetric() const;
  /// N_h: homotopy classes per start node; throws bb::InvalidInput unless symmetric().
  [[nodiscard]] int classes_per_start_node() const;
  /// The edge with these ends and crossings, or nullptr (a class with a self-motion cycle).
  [[nodiscard]] const SubtaskEdge* find(int from, int to, const std::array<int, 2>& crossings) const;
};

/// The sub-task roadmap of a kind for w = 1 or 2 closed manifolds; throws bb::InvalidInput otherwise.
[[nodiscard]] SubtaskRoadmap make_subtask_roadmap(SubtaskKind kind, int manifolds);
/// The roadmap of a sub-task with fixed ends (kind kStart, kTerminal or kWhole): R^{C_w} restricted to
/// the edges from local label start_label (-1: the start is a coregular value) and to end_label (-1:
/// the end is one), the fixed ends relabelled as the single node 0. Throws bb::InvalidInput when no
/// edge is left (two fixed ends on different manifolds) or neither end is fixed.
[[nodiscard]] SubtaskRoadmap make_fixed_end_roadmap(SubtaskKind kind, int manifolds, int start_label, int end_label);

}  // namespace bb::roadmap
