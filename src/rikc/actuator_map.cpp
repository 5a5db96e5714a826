#include "rikc/actuator_map.hpp"

#include <cmath>

#include "rikc/forward_map.hpp"

namespace bb::rikc {
namespace {

void check_size(const PlanarChain& chain, Eigen::Index size) {
  if (size != chain.joint_coordinates())
    throw InvalidInput("joint configuration: expected " + std::to_string(chain.joint_coordinates()) +
                       " coordinates, got " + std::to_string(size));
}

void check_positive_compliance(const PlanarChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q) {
  const int np = chain.kinematic_joints();
  for (int i = 0; i < np; ++i)
    if (!(q[np + i] > 0.0))
      throw InvalidInput("joint configuration: compliance " + chain.coordinate_name(np + i) +
                         " must be positive for the actuator map, got " + std::to_string(q[np + i]));
}

}  // namespace

void gravity_torque(const PlanarChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q, KinematicVector& g,
                    KinematicMatrix* dg_dq) {
  const int np = chain.kinematic_joints();
  g.setZero(np);
  if (dg_dq) dg_dq->setZero(np, np);
  if (!chain.has_gravity()) return;
  const ChainGeometry geo = chain_geometry(chain, q);
  // Moment-arm coefficient of link i's horizontal extent: a_i = w_i / 2 + sum_{j > i} w_j, so that
  // g_k = sum_{i >= k} a_i p_x,i (for 3R this is (2.45) with its typo corrected, DESIGN.md §4.2).
  KinematicVector a(np);
  double beyond = 0.0;
  for (int i = np - 1; i >= 0; --i) {
    a[i] = 0.5 * chain.gravity_weight(i) + beyond;
    beyond += chain.gravity_weight(i);
  }
  double sum_x = 0.0, sum_y = 0.0;
  KinematicVector suffix_y(np);
  for (int i = np - 1; i >= 0; --i) {
    sum_x += a[i] * geo.p(0, i);
    sum_y += a[i] * geo.p(1, i);
    g[i] = sum_x;
    suffix_y[i] = sum_y;
  }
  if (dg_dq)
    for (int k = 0; k < np; ++k)
      for (int m = 0; m < np; ++m) (*dg_dq)(k, m) = -suffix_y[std::max(k, m)];  // d p_x,i / d q_m = -p_y,i (i >= m)
}

void actuator_map(const PlanarChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q, JointVector& phi) {
  check_size(chain, q.size());
  const int np = chain.kinematic_joints();
  phi.resize(chain.joint_coordinates());
  if (!chain.has_vsa()) {
    for (int i = 0; i < np; ++i) phi[i] = chain.transmission_ratio(i) * q[i];
    return;
  }
  check_positive_compliance(chain, q);
  KinematicVector g;
  gravity_torque(chain, q, g);
  for (int i = 0; i < np; ++i) {
    phi[i] = chain.transmission_ratio(i) * (q[i] + q[np + i] * g[i]);  // (2.24)
    phi[np + i] = chain.vsa().actuator(q[np + i]);                      // (2.27)-(2.28)
  }
}

void actuator_jacobian(const PlanarChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q, JointMatrix& J_phi_q) {
  check_size(chain, q.size());
  const int np = chain.kinematic_joints();
  const int n = chain.joint_coordinates();
  J_phi_q.setZero(n, n);
  if (!chain.has_vsa()) {
    for (int i = 0; i < np; ++i) J_phi_q(i, i) = chain.transmission_ratio(i);
    return;
  }
  check_positive_compliance(chain, q);
  KinematicVector g;
  KinematicMatrix dg;
  gravity_torque(chain, q, g, &dg);
  for (int i = 0; i < np; ++i) {
    const double rho = chain.transmission_ratio(i);
    for (int k = 0; k < np; ++k) J_phi_q(i, k) = rho * ((i == k ? 1.0 : 0.0) + q[np + i] * dg(i, k));  // J_phi,pp
    J_phi_q(i, np + i) = rho * g[i];                                                                   // J_phi,pc
    J_phi_q(np + i, np + i) = chain.vsa().actuator_derivative(q[np + i]);                              // J_phi,cc
  }
}

void weighting_matrix(const PlanarChain& chain, Criterion criterion, const Eigen::Ref<const Eigen::VectorXd>& q,
                      JointMatrix& W) {
  const int n = chain.joint_coordinates();
  if (criterion == Criterion::kJointVelocity) {
    W.setIdentity(n, n);
    return;
  }
  JointMatrix J_phi;
  actuator_jacobian(chain, q, J_phi);
  W.noalias() = J_phi.transpose() * J_phi;  // (2.33)
}

}  // namespace bb::rikc
