#pragma once
// The joint-limit bifurcations of the 3R-VSA's RIKC solution space (Sec. 4.4): boundary-edge paths
// (Sec. 4.4.1, feasible/boundary_edge_planner) from every limit-bounded end of every feasible
// self-motion path in S (the task start, forward), T (the task end, backward) and C (the coregular
// self-motion paths at each coregular value: the kinematic q(psi) paths and the compliance
// self-motion q(psi_c), forward and backward), each end classified (task end, premature
// termination with two saturations, a joint-limit tangency that is a bifurcation or a termination),
// and the unique bifurcation and termination points among them (Sec. 4.4.2).
#include <vector>

#include "arms/planar_3r_vsa/rikc_coregular_values.hpp"
#include "feasible/boundary_edge_planner.hpp"

namespace bb::arms {

/// Where a boundary edge starts: a limit-bounded end of a feasible self-motion path.
struct BoundaryEdgeStart {
  enum class Set { kStart, kTerminal, kCoregular };
  Set set = Set::kStart;
  int coregular = -1;  ///< the coregular value (kCoregular)
  bool compliance_self_motion = false;  ///< on q(psi_c) (else a kinematic self-motion path)
  double t = 0.0;
  JointVector q;
  int coordinate = -1;  ///< saturated there
  bool upper = false;
  int manifold = 0;     ///< the identification number of q (0 on q(psi_c), at the alignment)
  Elbow elbow = Elbow::kUp;
};

struct RikcBoundaryEdge {
  BoundaryEdgeStart start;
  bool forward = true;
  feasible::BoundaryEdgeResult result;
};

/// A unique end point of boundary edges: a joint-limit bifurcation or a premature termination.
struct RikcLimitPoint {
  double t = 0.0;
  JointVector q;
  Elbow elbow = Elbow::kUp;
  int manifold = 0;
  feasible::BoundaryEdgeEnd end = feasible::BoundaryEdgeEnd::kJointLimitBifurcation;
  std::vector<int> edges;  ///< the boundary edges ending there
};

struct RikcJointLimitAnalysis {
  std::vector<RikcBoundaryEdge> edges;
  std::vector<RikcLimitPoint> bifurcations;  ///< joint-limit bifurcations, increasing in t
  std::vector<RikcLimitPoint> terminations;  ///< premature terminations (two saturated or tangent), increasing in t
  int skipped_starts = 0;  ///< starts off the task by more than 1e-9 (ill-conditioned next to an apex)
};

/// Throws bb::InvalidInput when a task end leaves the dexterous W-sheet.
[[nodiscard]] RikcJointLimitAnalysis rikc_joint_limit_bifurcations(const RikcSelfMotionManifolds& manifolds,
                                                                   const rikc::TaskManipulationPath& task,
                                                                   const std::vector<RikcCoregularValue>& coregular,
                                                                   const feasible::BoundaryEdgeOptions& options = {});

}  // namespace bb::arms
