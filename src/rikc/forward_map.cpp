#include "rikc/forward_map.hpp"

#include <cmath>

namespace bb::rikc {
namespace {


// d t_j / d q_k: translational part -r_max(j,k) (2.44), rotational part 0.
TwistVector twist_derivative(const ChainGeometry& g, const TaskSpace& space, int j, int k) {
  TwistVector d(space.kinematic_dim());
  d.setZero();
  d.head<2>() = -g.r.col(std::max(j, k));
  return d;
}

}  // namespace

void check_compatible(const PlanarChain& chain, const TaskSpace& space) {
  if (space.compliance && !chain.has_vsa())
    throw InvalidInput("task: a compliance task needs a VSA at every joint (robot.vsa), but the chain is rigid");
  if (!space.compliance && chain.has_vsa())
    throw InvalidInput("task: the chain has VSAs (robot.vsa) but the task has no compliance path (task.compliance)");
  if (chain.joint_coordinates() <= space.dim())
    throw InvalidInput("task: not redundant: " + std::to_string(chain.joint_coordinates()) +
                       " joint coordinates for " + std::to_string(space.dim()) + " task coordinates");
}

ChainGeometry chain_geometry(const PlanarChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q) {
  const int np = chain.kinematic_joints();
  ChainGeometry g;
  g.p.resize(2, np);
  g.r.resize(2, np);
  double s = 0.0;
  for (int i = 0; i < np; ++i) {
    s += q[i];
    g.p.col(i) << chain.link_length(i) * std::cos(s), chain.link_length(i) * std::sin(s);
  }
  Vector2 acc = Vector2::Zero();
  for (int i = np - 1; i >= 0; --i) {
    acc += g.p.col(i);
    g.r.col(i) = acc;
  }
  g.tip = acc;
  g.psi = s;
  return g;
}

TwistVector twist(const ChainGeometry& g, const TaskSpace& space, int i) {
  TwistVector t(space.kinematic_dim());
  t[0] = -g.r(1, i);
  t[1] = g.r(0, i);
  if (space.kinematic_dim() == 3) t[2] = 1.0;
  return t;
}

ComplianceMatrix task_compliance(const PlanarChain& chain, const TaskSpace& space,
                                 const Eigen::Ref<const Eigen::VectorXd>& q) {
  chain.check_configuration_size(q.size());
  if (!chain.has_vsa()) throw InvalidInput("task compliance: the chain is rigid (no robot.vsa)");
  const int np = chain.kinematic_joints();
  const int mp = space.kinematic_dim();
  const ChainGeometry g = chain_geometry(chain, q);
  ComplianceMatrix c = ComplianceMatrix::Zero(mp, mp);
  for (int i = 0; i < np; ++i) {
    const TwistVector t = twist(g, space, i);
    c.noalias() += q[np + i] * t * t.transpose();  // (2.14)
  }
  return c;
}

void forward_map(const PlanarChain& chain, const TaskSpace& space, const Eigen::Ref<const Eigen::VectorXd>& q,
                 TaskVector& x, TaskJacobian* J_x_q) {
  chain.check_configuration_size(q.size());
  check_compatible(chain, space);
  const int np = chain.kinematic_joints();
  const int mp = space.kinematic_dim();
  const int m = space.dim();
  const ChainGeometry g = chain_geometry(chain, q);

  x.resize(m);
  x.head<2>() = g.tip;  // (2.42)
  if (mp == 3) x[2] = g.psi;

  // Twists, one column each: J_pp (2.43).
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxKinematicTask, kMaxKinematicJoints>
      t(mp, np);
  for (int i = 0; i < np; ++i) t.col(i) = twist(g, space, i);

  if (space.compliance) {
    ComplianceMatrix c = ComplianceMatrix::Zero(mp, mp);
    for (int i = 0; i < np; ++i) c.noalias() += q[np + i] * t.col(i) * t.col(i).transpose();  // (2.14)
    sort_upper(c, x.segment(mp, space.compliance_dim()));                                       // (2.16)
  }
  if (J_x_q == nullptr) return;

  TaskJacobian& J = *J_x_q;
  J.setZero(m, chain.joint_coordinates());
  J.topLeftCorner(mp, np) = t;  // J_pp; J_pc = 0
  if (!space.compliance) return;
  const int mc = space.compliance_dim();
  for (int k = 0; k < np; ++k) {
    // (2.20), first case: dC_x/dq_k = sum_j q_cj (dt_j t_j^T + t_j dt_j^T)
    ComplianceMatrix dc = ComplianceMatrix::Zero(mp, mp);
    for (int j = 0; j < np; ++j) {
      const TwistVector dt = twist_derivative(g, space, j, k);
      dc.noalias() += q[np + j] * (dt * t.col(j).transpose() + t.col(j) * dt.transpose());
    }
    sort_upper(dc, J.col(k).segment(mp, mc));  // (2.19)
  }
  for (int k = 0; k < np; ++k) {
    // (2.20) second case with (2.21): dC_x/dq_ck = t_k t_k^T
    const ComplianceMatrix dc = t.col(k) * t.col(k).transpose();
    sort_upper(dc, J.col(np + k).segment(mp, mc));
  }
}

}  // namespace bb::rikc
