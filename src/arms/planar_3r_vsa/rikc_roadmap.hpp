#pragma once
// The bb-roadmap of the 3R-VSA's RIKC solution space (Sec. 4.5). Nodes (Sec. 4.5.1), sorted by t:
// the feasible self-motion paths of the task ends (S, T), the four bifurcation branches of every
// feasible singularity (B_cr: the kinematic coregular path on either side of the singular point and
// the two branches of q(psi_c)), the two branches of every joint-limit bifurcation (B_r, from the
// boundary edges of Sec. 4.4) and the premature terminations where a feasible path is born or dies
// (P). The feasible parts of q(psi_c) that do not reach the singularity (C_f) are no nodes, but a
// path crosses its twist alignment there.
//
// Edges (Sec. 4.5.2): from a node, the feasible self-motion path just after it is followed forward
// in time on its manifold (the thesis's identification number) until the first later node whose
// path just before it is the followed one; at a C_f on the way the path passes into the manifold on
// the other side of the alignment and is followed on (the thesis's step 4). The thesis finds the
// node by identification numbers alone, reassigned with the boundary-edge planner where joint
// limits split a manifold's feasible set; here the path is followed in closed form (its two bounds
// located at every step), which also tells several feasible paths of one manifold apart at the task
// ends, where the thesis's reassignment does not reach. Whatever the following meets that no node
// explains (a path that splits, merges or dies between nodes) is reported, not smoothed over.
#include <array>
#include <string>
#include <vector>

#include "arms/planar_3r_vsa/rikc_alignment_crossings.hpp"
#include "arms/planar_3r_vsa/rikc_joint_limit_bifurcations.hpp"

namespace bb::arms {

enum class RikcNodeKind { kStart, kTerminal, kSingularityBranch, kJointLimitBranch, kPrematureTermination };
[[nodiscard]] std::string to_string(RikcNodeKind kind);

/// One side of a node: the feasible self-motion path just before or just after it, named by its
/// manifold (identification number; 0 where there is none: before a start or a birth, after a
/// terminal or a death) and one configuration on it, at time t and tip orientation psi.
struct RikcNodeSide {
  int manifold = 0;
  double t = 0.0, psi = 0.0;
};

struct RikcRoadmapNode {
  RikcNodeKind kind = RikcNodeKind::kStart;
  double t = 0.0;
  Elbow elbow = Elbow::kUp;
  /// What it comes from: the S/T path (index into feasible_paths), the coregular value, the
  /// joint-limit bifurcation or the termination (indices into the analyses passed in).
  int source = -1;
  /// "kinematic below", "kinematic above", "q(psi_c) upper", "q(psi_c) lower"; "lower", "upper" (the
  /// two sides of a joint-limit bifurcation in psi); "birth", "death"; "" for S and T.
  std::string branch;
  RikcNodeSide before, after;
  std::string label;  ///< S1.., T1.., B1.. (singularity), L1.. (joint limit), P1..
};

/// A feasible coregular self-motion path of C_f: a crossing of an alignment without a bifurcation.
struct RikcCoregularCrossing {
  int value = 0;
  bool upper = false;
  int branch = 0;  ///< index into rikc_alignment_crossings' branches
  double t = 0.0;
  Elbow elbow = Elbow::kUp;
  RikcNodeSide before, after;
};

struct RikcRoadmapEdge {
  int from = 0, to = 0;   ///< nodes
  std::vector<int> via;   ///< the C_f crossings the path passes, in order
  /// The followed path's midline, increasing in t: from the side after `from` to the last point
  /// followed before `to` (on the manifolds the crossings pass into), at most 1e-3 apart in t but
  /// where a step of the following was longer (up to max_step). The seeds of a route's joint paths.
  std::vector<RikcNodeSide> path;
};

struct RikcRoadmapOptions {
  /// a singularity branch's and a C_f crossing's sides are read at t* -+ this: beyond the folds of
  /// a compliance limit next to an apex (Sec. 4.6.2's joint-limit points hiding C_f markers, ~1e-8 on the crank)
  double coregular_offset = 1e-7;
  double limit_offset = 1e-7;      ///< a birth's sides at t -+ this (raised to 1e-4 until they differ)
  double probe_offset = 1e-6;      ///< a followed path is probed for a split this long after each point of Sec. 4.4
  int end_samples = 2048;          ///< samples per manifold for the feasible paths of S and T
  double max_step = 0.01;          ///< largest step in t of the following
  double min_step = 1e-12;         ///< a change of a followed path at a smaller step is an event no node explains
};

struct RikcRoadmap {
  std::vector<RikcRoadmapNode> nodes;  ///< increasing t
  std::vector<RikcCoregularCrossing> crossings;
  std::vector<RikcRoadmapEdge> edges;
  std::vector<int> starts, terminals;        ///< nodes
  std::vector<std::vector<double>> routes;   ///< per start, per terminal
  /// per start: the terminals on its own feasible path (t = 1 is t = 0 on a periodic task)
  std::vector<std::vector<int>> closing_terminals;
  double total = 0.0, cyclic = 0.0;          ///< routes; cyclic: from a start to the terminal on the same feasible path
  std::array<double, 2> total_by_elbow{0.0, 0.0}, cyclic_by_elbow{0.0, 0.0};
  int corners = 0;  ///< terminations of boundary edges where the feasible path goes on (two limits meet): no nodes
  int unresolved_crossings = 0;
  std::vector<std::string> inconsistencies;  ///< what the following met that no node explains
};

/// Throws bb::InvalidInput for options out of range, a coregular value within 1e-6 of a task end,
/// or a task point outside the dexterous W-sheet (naming its time).
[[nodiscard]] RikcRoadmap rikc_roadmap(const RikcSelfMotionManifolds& manifolds, const rikc::TaskManipulationPath& task,
                                       const std::vector<RikcCoregularValue>& coregular, const RikcJointLimitAnalysis& limits,
                                       const RikcRoadmapOptions& options = {});

/// The roadmap in Graphviz DOT: S and T white, singularity branches black, joint-limit branches
/// grey, premature terminations as circled crosses (Figs. 4.10a, 4.11a); edges labelled with the
/// C_f crossings they pass.
[[nodiscard]] std::string to_dot(const RikcRoadmap& roadmap);

}  // namespace bb::arms
