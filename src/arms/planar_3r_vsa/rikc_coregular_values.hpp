#pragma once
// The singularity bifurcations of the 3R-VSA on a particle-planar compliance task (Sec. 4.3). At a
// twist alignment (4.3) the arm's compliance is that of a 2R chain with twists t_i and t_k and the
// combined compliance q_cc = q_ci + alpha^2 q_cj (4.6)-(4.7); the 2R chain realises C_x iff
// r_i^T C_x r_k = 0 (4.8). The coregular values are the roots of (4.8) along each alignment
// configuration over the whole task, two elbow poses times four cases. At each, the compliances of
// the aligned joints trade off along the compliance self-motion q(psi_c) (4.9)-(4.10), bounded by
// the VSA limits (4.11)-(4.13), and the singular configuration, where q(psi_c) meets the kinematic
// self-motion q(psi), is located by minimising 1 / cond(J) over psi_c (Sec. 4.3.4).
#include <vector>

#include "arms/planar_3r_vsa/rikc_self_motion_manifolds.hpp"
#include "rikc/task_manipulation_path.hpp"

namespace bb::arms {

struct RikcCoregularSearchOptions {
  int samples = 4001;  ///< uniform times on [0, 1] bracketing the roots of (4.8)
  /// A local extremum of the normalised (4.8) no farther than this from zero, without a sign
  /// change, is reported as a tangency (the task touches the condition without crossing it).
  double tangency_tolerance = 1e-9;
};

struct RikcCoregularValue {
  double t = 0.0;
  Elbow elbow = Elbow::kUp;
  TwistAlignment alignment = TwistAlignment::kAPlus;
  /// d/dt of the normalised condition (4.8) at the root; a tangency has none (0).
  double slope = 0.0;
  bool tangency = false;
  Eigen::Vector3d q_p = Eigen::Vector3d::Zero();  ///< the alignment configuration
  double psi = 0.0;                               ///< its tip orientation psi*
  int manifold_below = 0, manifold_above = 0;     ///< the manifolds on either side of psi* (lower, higher psi)
  int aligned_i = 0, aligned_j = 0, independent = 0;  ///< joints (0-based): t_j = alpha t_i, and k
  double alpha = 0.0;
  double combined_compliance = 0.0;     ///< q_cc (4.7), of the 2R chain's first joint
  double independent_compliance = 0.0;  ///< q_ck
  double psi_c_min = 0.0, psi_c_max = 0.0;  ///< the feasible compliance self-motion (4.13)
  double psi_c_singular = 0.0;              ///< the singularity on q(psi_c) (Sec. 4.3.4)
  JointVector singular;                     ///< the singular configuration
  double singular_value_ratio = 0.0;        ///< sigma_min(J) / sigma_max(J) there
  /// The ratio is below 1e-6 (else the search found no singular point on q(psi_c): reported, and
  /// psi_c_singular, feasible and the crossing direction are not to be trusted).
  bool singularity_located = false;
  /// A feasible singularity: psi_c_min < psi_c_singular < psi_c_max and q_ck within its limits.
  /// Otherwise the bifurcation happens at a joint limit before or after t (Sec. 4.3.4).
  bool feasible = false;
  /// Which way a joint path crosses the alignment through q(psi_c) (Fig. 4.5): through psi_c above
  /// the singularity from manifold_below (before t) to manifold_above (after t) when true, the
  /// other way when false; through psi_c below it, the opposite. A t-monotone path through the
  /// apex (t, psi*) with psi - psi*(t) = u (t - t*) reaches q(psi_c) at a psi_c that is monotone in
  /// 1 / u, psi_c_singular at u = +-infinity (the kinematic self-motion at t).
  bool upper_branch_rises = true;
};

/// The configuration q(psi_c) of the compliance self-motion of a coregular value (4.9)-(4.10).
[[nodiscard]] JointVector compliance_self_motion(const RikcCoregularValue& value, double psi_c);

/// Every coregular value of the task, increasing in t (ties: elbow, then case). Throws
/// bb::InvalidInput naming the time when a sampled task point leaves the dexterous W-sheet.
[[nodiscard]] std::vector<RikcCoregularValue> rikc_coregular_values(const RikcSelfMotionManifolds& manifolds,
                                                                    const rikc::TaskManipulationPath& task,
                                                                    const RikcCoregularSearchOptions& options = {});

}  // namespace bb::arms
