#pragma once
// The actuator map phi = h(q) (2.24), (2.28), with gravity compensation, its Jacobian
// J_phi_q (2.30), and the redundancy-resolution weighting W (2.33), (3.15), (4.20).
#include <Eigen/Core>

#include "rikc/planar_chain.hpp"
#include "rikc/types.hpp"

namespace bb::rikc {

/// Gravity torques g(q_p) = dV/dq_p with V = sum_j w_j y_cm,j (mass centres mid-link; gravity along
/// -y), the corrected (2.45). With dg_dq given, also its Jacobian (symmetric: the Hessian of V).
void gravity_torque(const PlanarChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q, KinematicVector& g,
                    KinematicMatrix* dg_dq = nullptr);

/// True when q lies in the actuator map's domain: every joint compliance positive (a rigid arm:
/// always). The integrators' trial points can step past q_c = 0; they test this instead of letting
/// the map throw.
[[nodiscard]] bool in_actuator_domain(const PlanarChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q);

/// phi = h(q): rigid arm phi = rho o q; VSA arm phi_p = rho o (q_p + C_q g(q_p)) (2.24),
/// phi_c = ln(q_c / c0) / xi (2.28). Throws bb::InvalidInput for a non-positive compliance.
void actuator_map(const PlanarChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q, JointVector& phi);

/// J_phi_q = dh/dq (2.30): [[diag(rho)(I + C_q dg/dq_p), diag(rho) diag(g)], [0, diag(1/(xi q_c))]].
void actuator_jacobian(const PlanarChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q, JointMatrix& J_phi_q);

/// The redundancy-resolution criterion: which velocity norm the planner minimises.
enum class Criterion {
  kActuatorVelocity,  ///< W = J_phi^T J_phi (2.33): minimum actuator-velocity norm
  kJointVelocity,     ///< W = I: minimum joint-velocity norm
};

/// W(q) for a criterion.
void weighting_matrix(const PlanarChain& chain, Criterion criterion, const Eigen::Ref<const Eigen::VectorXd>& q,
                      JointMatrix& W);

/// Whether W(q) does not depend on q: W = I, or a rigid arm's diag(rho)^2 (2.33). Callers may then
/// factor it once.
[[nodiscard]] bool constant_weight(const PlanarChain& chain, Criterion criterion);

/// Where W(q) is diagonal with each entry a function of its own coordinate only (W = I, rigid arms,
/// VSAs without gravity: (4.20)), W_cc = w(q_c) and its first two derivatives; false otherwise.
bool separable_weight(const PlanarChain& chain, Criterion criterion, int c, double q_c, double& w, double& dw, double& ddw);

/// The gradient in q of v^T W(q) v at fixed v: g_k = 2 (J_phi v)^T (dJ_phi/dq_k v), zero for W = I
/// and for rigid arms. It is the configuration term of the gradient of the path cost (3.2).
void weighting_gradient(const PlanarChain& chain, Criterion criterion, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& v, JointVector& g);

}  // namespace bb::rikc
