#pragma once
// The boundary-edge planner (Sec. 4.4.1): the instantaneous planner with one coordinate
// pre-saturated at its limit, forward or backward in time, tracking an edge of the feasible
// solution space, and the classification of where the edge ends:
//  - the task end (t = 1 forward, t = 0 backward);
//  - premature termination with two coordinates saturated (rank(S) < m: two edges meet);
//  - a joint-limit tangency: a joint-limit bifurcation when a path continues past it once the
//    coordinate is released, premature termination otherwise.
#include <string>

#include "instant/instantaneous_planner.hpp"

namespace bb::feasible {

enum class BoundaryEdgeEnd {
  kTaskEnd,
  kPrematureTwoSaturated,
  kPrematureTangency,
  kJointLimitBifurcation,
};
[[nodiscard]] const char* to_string(BoundaryEdgeEnd end);

struct BoundaryEdgeOptions {
  instant::InstantaneousOptions planner;     ///< criterion, tolerances; t_start/t_stop/presaturated are set by the call
  double release_probe = 0.01;      ///< how far past the edge's end a released path must get (in t)
  double release_backoff = 1e-3;    ///< the released path starts from the edge this long before its end
  double limit_tolerance = 1e-7;    ///< a coordinate this close to a limit counts as saturated
};

struct BoundaryEdgeResult {
  instant::InstantaneousResult edge;          ///< the path along the edge
  BoundaryEdgeEnd end = BoundaryEdgeEnd::kTaskEnd;
  double t_end = 0.0;
  int second_coordinate = -1;        ///< the other saturated coordinate (kPrematureTwoSaturated)
  bool second_upper = false;
  double released_t_end = 0.0;       ///< how far the released probe got (tangency cases)
  std::string message;
};

/// Tracks the edge where `coordinate` sits at its lower or upper limit, from (t_start, q_start)
/// forward (t to 1) or backward (t to 0). q_start must realise the task and lie on that limit.
[[nodiscard]] BoundaryEdgeResult plan_boundary_edge(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                                                    double t_start, const JointVector& q_start, int coordinate, bool upper,
                                                    bool forward, const BoundaryEdgeOptions& options = {});

}  // namespace bb::feasible
