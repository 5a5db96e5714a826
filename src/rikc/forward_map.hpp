#pragma once
// The compliance-extended forward map f(q) = [f_p(q); f_c(q)] and the total Jacobian J_x_q
// (2.12)-(2.21) of a planar chain. Conventions (docs/errata.md §0): relative angles, s_i = q_1+..+q_i,
// link vectors p_i = l_i (cos s_i, sin s_i), r_i = p_i + .. + p_np (joint i to tip), translational
// twist t_i = Omega r_i with Omega = [[0,-1],[1,0]], general planar twist [Omega r_i; 1].
#include <Eigen/Core>

#include "rikc/planar_chain.hpp"
#include "rikc/task_space.hpp"
#include "rikc/types.hpp"

namespace bb::rikc {

using LinkVectors = Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::ColMajor, 2, kMaxKinematicJoints>;

/// The geometry of one kinematic configuration q_p.
struct ChainGeometry {
  LinkVectors p;   ///< p_i, link i's distal point relative to joint i (2.41)
  LinkVectors r;   ///< r_i = sum_{j >= i} p_j, joint i to the tip
  Vector2 tip;     ///< f_p position (2.42)
  double psi = 0;  ///< tip orientation s_np
};

/// Uses the first n_p entries of q (the kinematic joint angles).
[[nodiscard]] ChainGeometry chain_geometry(const PlanarChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q);

/// Twist t_i of joint i in the task space's kinematic coordinates (a column of J_pp, (2.43)).
[[nodiscard]] TwistVector twist(const ChainGeometry& geometry, const TaskSpace& space, int i);

/// C_x = sum_i q_ci t_i t_i^T = J_pp C_q J_pp^T  (2.14)-(2.15). Needs a VSA chain.
[[nodiscard]] ComplianceMatrix task_compliance(const PlanarChain& chain, const TaskSpace& space,
                                               const Eigen::Ref<const Eigen::VectorXd>& q);

/// x = f(q)  (2.16); with J_x_q given, also the total Jacobian (2.13), (2.19)-(2.21).
/// Throws bb::InvalidInput when q's size or the task space does not fit the chain.
void forward_map(const PlanarChain& chain, const TaskSpace& space, const Eigen::Ref<const Eigen::VectorXd>& q,
                 TaskVector& x, TaskJacobian* J_x_q = nullptr);

/// Throws unless the chain and the task space fit together (VSA chain <-> compliance task, n > m).
void check_compatible(const PlanarChain& chain, const TaskSpace& space);

}  // namespace bb::rikc
