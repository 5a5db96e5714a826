#pragma once
// Where a joint path can cross a twist alignment of the 3R-VSA (Sec. 4.3, Fig. 4.5): only through
// the apex (t*, psi*) of a coregular value, along a feasible part of a branch of its compliance
// self-motion q(psi_c). Near the apex the compliances of a configuration on the wedge
// psi - psi*(t) = u (t - t*) tend to q(psi_c) at a psi_c monotone in 1 / u (q_ci ~ a + b / u), so
// each branch's feasible part is a wedge of slopes u between u_near and u_far, and a path through
// it passes from the manifold on one side of the alignment before t* to the other after.
#include <vector>

#include "arms/planar_3r_vsa/rikc_coregular_values.hpp"

namespace bb::arms {

/// The feasible part of one branch of a coregular value's q(psi_c).
struct RikcCrossingBranch {
  int value = 0;        ///< index into the coregular values
  bool upper = false;   ///< the branch psi_c > psi_c_singular (else below)
  double psi_c_lower = 0.0, psi_c_upper = 0.0;  ///< its feasible part
  double psi_c = 0.0;   ///< the middle of the feasible part
  double u = 0.0;       ///< the wedge slope of the middle
  double ratio = 1.0;   ///< the ratio of the wedge's |u| range (>= 1; infinite when it reaches the singularity)
  /// |u| at the ends of the feasible part, signed like u; 0 for the end at the singularity (u infinite)
  double u_near = 0.0, u_far = 0.0;
  int from = 0, to = 0;  ///< the identification numbers before and after t*
  /// The feasible part ends at the singular configuration (a singularity bifurcation branch, the
  /// thesis's B_cr); else it is a feasible coregular self-motion path of C_f (Sec. 4.5.1).
  bool at_singularity = false;
};

struct RikcAlignmentCrossings {
  std::vector<RikcCrossingBranch> branches;
  /// Coregular values with a feasible part of q(psi_c) whose branches cannot be placed (the
  /// singularity not located, or no configuration next to the apex): their crossings are unknown.
  int unresolved = 0;
};

/// The feasible crossing branches of every coregular value that is not a tangency. tau: the time
/// offset from t* at which the wedge's coefficients are read (a configuration at t* + tau).
[[nodiscard]] RikcAlignmentCrossings rikc_alignment_crossings(const RikcSelfMotionManifolds& manifolds,
                                                              const rikc::TaskManipulationPath& task,
                                                              const std::vector<RikcCoregularValue>& coregular, double tau = 1e-8);

}  // namespace bb::arms
