#include "rikc/actuator_map.hpp"

#include <cmath>

#include "rikc/forward_map.hpp"

namespace bb::rikc {
namespace {


void check_positive_compliance(const PlanarChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q) {
  const int np = chain.kinematic_joints();
  for (int i = 0; i < np; ++i)
    if (!(q[np + i] > 0.0))
      throw InvalidInput("joint configuration: compliance " + chain.coordinate_name(np + i) +
                         " must be positive for the actuator map, got " + std::to_string(q[np + i]));
}

}  // namespace

bool in_actuator_domain(const PlanarChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (!chain.has_vsa()) return true;
  const int np = chain.kinematic_joints();
  for (int i = 0; i < np; ++i)
    if (!(q[np + i] > 0.0)) return false;
  return true;
}

void gravity_torque(const PlanarChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q, KinematicVector& g,
                    KinematicMatrix* dg_dq) {
  const int np = chain.kinematic_joints();
  g.setZero(np);
  if (dg_dq) dg_dq->setZero(np, np);
  if (!chain.has_gravity()) return;
  const ChainGeometry geo = chain_geometry(chain, q);
  // Moment-arm coefficient of link i's horizontal extent: a_i = w_i / 2 + sum_{j > i} w_j, so that
  // g_k = sum_{i >= k} a_i p_x,i (for 3R this is (2.45) with its typo corrected, docs/errata.md §2).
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
  chain.check_configuration_size(q.size());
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
  chain.check_configuration_size(q.size());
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

bool constant_weight(const PlanarChain& chain, Criterion criterion) {
  return criterion == Criterion::kJointVelocity || !chain.has_vsa();  // actuator_jacobian: diag(rho) without VSAs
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

namespace bb::rikc {

void weighting_gradient(const PlanarChain& chain, Criterion criterion, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& v, JointVector& g) {
  const int n = chain.joint_coordinates(), np = chain.kinematic_joints();
  g.setZero(n);
  if (criterion == Criterion::kJointVelocity || !chain.has_vsa()) return;
  JointMatrix J_phi;
  actuator_jacobian(chain, q, J_phi);
  const JointVector a = J_phi * v;  // phi-dot
  // dJ_phi/dq_k v, column by column of the structure (2.30):
  //   J_phi,cc = diag(1 / (xi qc_i))            -> d/dqc_i: -1 / (xi qc_i^2) on (c_i, c_i)
  //   J_phi,pp = diag(rho)(I + C_q G(q_p))       -> d/dq_p,l: diag(rho) C_q dG/dq_l;  d/dqc_i: rho_i e_i G_i.
  //   J_phi,pc = diag(rho) diag(g(q_p))          -> d/dq_p,l: diag(rho) diag(G_{., l})
  // with G = dg/dq_p, G_km = -Y_max(k,m) and dG_km/dq_l = -X_max(k,m,l), X_i, Y_i the suffix sums of
  // a_j p_x,j and a_j p_y,j (the moment-arm sums of gravity_torque).
  for (int i = 0; i < np; ++i) {
    const double qc = q[np + i];
    g[np + i] += 2.0 * a[np + i] * (-chain.vsa().actuator_derivative(qc) / qc) * v[np + i];
  }
  if (!chain.has_gravity()) return;
  const ChainGeometry geo = chain_geometry(chain, q);
  KinematicVector w(np), X(np), Y(np);
  double beyond = 0.0;
  for (int i = np - 1; i >= 0; --i) {
    w[i] = 0.5 * chain.gravity_weight(i) + beyond;
    beyond += chain.gravity_weight(i);
  }
  double sx = 0.0, sy = 0.0;
  for (int i = np - 1; i >= 0; --i) {
    sx += w[i] * geo.p(0, i);
    sy += w[i] * geo.p(1, i);
    X[i] = sx;
    Y[i] = sy;
  }
  for (int l = 0; l < np; ++l) {  // d/dq_p,l
    double s = 0.0;
    for (int i = 0; i < np; ++i) {
      double row = 0.0;  // (dJ_phi/dq_l v)_i for kinematic row i
      for (int m = 0; m < np; ++m) row += q[np + i] * (-X[std::max({i, m, l})]) * v[m];
      row += -Y[std::max(i, l)] * v[np + i];
      s += a[i] * chain.transmission_ratio(i) * row;
    }
    g[l] += 2.0 * s;
  }
  for (int i = 0; i < np; ++i) {  // d/dqc_i: row i of the pp block gains rho_i G_{i, .}
    double row = 0.0;
    for (int m = 0; m < np; ++m) row += -Y[std::max(i, m)] * v[m];
    g[np + i] += 2.0 * a[i] * chain.transmission_ratio(i) * row;
  }
}

}  // namespace bb::rikc

namespace bb::rikc {

bool separable_weight(const PlanarChain& chain, Criterion criterion, int c, double q_c, double& w, double& dw, double& ddw) {
  dw = ddw = 0.0;
  if (criterion == Criterion::kJointVelocity) {
    w = 1.0;
    return true;
  }
  if (chain.has_gravity()) return false;
  const int np = chain.kinematic_joints();
  if (c < np) {
    w = chain.transmission_ratio(c) * chain.transmission_ratio(c);
    return true;
  }
  const double xi = chain.vsa().xi;  // w = (xi q)^-2  (4.20)
  w = 1.0 / (xi * xi * q_c * q_c);
  dw = -2.0 * w / q_c;
  ddw = 6.0 * w / (q_c * q_c);
  return true;
}

}  // namespace bb::rikc
