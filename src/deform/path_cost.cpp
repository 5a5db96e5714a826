#include "deform/path_cost.hpp"

#include <cmath>
#include <limits>

namespace bb::deform {
namespace {
// Gauss-Legendre nodes and weights on [-1, 1]
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  switch (n) {
    case 1: x = {0.0}, w = {2.0}; break;
    case 2: x = {-0.5773502691896257, 0.5773502691896257}, w = {1.0, 1.0}; break;
    case 3: x = {-0.7745966692414834, 0.0, 0.7745966692414834}, w = {5.0 / 9, 8.0 / 9, 5.0 / 9}; break;
    case 4:
      x = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
      w = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
      break;
    case 5:
      x = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
      w = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665, 0.2369268850561891};
      break;
    default: throw InvalidInput("deformation: gauss_points must be 1 to 5, got " + std::to_string(n));
  }
}
}  // namespace

PathCost::PathCost(const rikc::PlanarChain& chain, rikc::Criterion criterion, const JointPathSpline& spline, int gauss_points,
                   SplineCoordinates coordinates)
    : chain_(chain),
      criterion_(criterion),
      spline_(spline),
      np_vsa_(chain.has_vsa() ? chain.kinematic_joints() : -1),
      coordinates_(coordinates) {
  std::vector<double> gx, gw;
  gauss_legendre(gauss_points, gx, gw);
  const auto& knots = spline.times();
  for (size_t i = 0; i + 1 < knots.size(); ++i) {
    const double a = knots[i], b = knots[i + 1];
    for (size_t g = 0; g < gx.size(); ++g) {
      t_.push_back(0.5 * (a + b) + 0.5 * (b - a) * gx[g]);
      w_.push_back(0.5 * (b - a) * gw[g]);
      local_.push_back(spline.local(t_.back()));
    }
  }
}

double PathCost::evaluate(const Eigen::MatrixXd& Y, const Eigen::VectorXd& shift, Eigen::MatrixXd* dG_dY) const {
  const Eigen::Index n = Y.cols();
  const Eigen::MatrixXd M = spline_.second_derivatives(Y, shift);
  Eigen::MatrixXd dG_dM;
  if (dG_dY) dG_dY->setZero(Y.rows(), n), dG_dM.setZero(Y.rows(), n);
  const bool shifted = shift.size() == n;
  double G = 0.0;
  JointMatrix W;
  JointVector q(n), qd(n), g, Wqd, gq(n);
  for (size_t j = 0; j < local_.size(); ++j) {
    const LocalWeights& l = local_[j];
    q = (l.cy0 * Y.row(l.a) + l.cy1 * Y.row(l.b) + l.cm0 * M.row(l.a) + l.cm1 * M.row(l.b)).transpose();
    qd = (l.dy0 * Y.row(l.a) + l.dy1 * Y.row(l.b) + l.dm0 * M.row(l.a) + l.dm1 * M.row(l.b)).transpose();
    if (l.seam && shifted) {
      q += l.cy1 * shift;
      qd += l.dy1 * shift;
    }
    coordinates_.to_joint(q, qd);  // (s, sdot) -> (q, qdot); the identity unless compliances are in log
    // outside the actuator map's domain (a joint compliance <= 0, where the spline between nodes
    // on a compliance limit overshoots it) the cost is undefined: NaN, and the optimiser steps back
    for (Eigen::Index i = np_vsa_; np_vsa_ >= 0 && i < n; ++i)
      if (!(q[i] > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    rikc::weighting_matrix(chain_, criterion_, q, W);
    Wqd = W * qd;
    G += w_[j] * 0.5 * qd.dot(Wqd);  // (3.2)
    if (!dG_dY) continue;
    rikc::weighting_gradient(chain_, criterion_, q, qd, g);
    // dL/dq = 1/2 g, dL/dqdot = W qdot, in spline coordinates, then through the local weights
    gq = 0.5 * g;
    coordinates_.gradient_to_spline(q, qd, gq, Wqd);
    const double a = w_[j];
    dG_dY->row(l.a) += a * (l.cy0 * gq + l.dy0 * Wqd).transpose();
    dG_dY->row(l.b) += a * (l.cy1 * gq + l.dy1 * Wqd).transpose();
    dG_dM.row(l.a) += a * (l.cm0 * gq + l.dm0 * Wqd).transpose();
    dG_dM.row(l.b) += a * (l.cm1 * gq + l.dm1 * Wqd).transpose();
  }
  if (dG_dY) spline_.add_through_second_derivatives(dG_dM, *dG_dY);
  return G;
}

bool PathCost::hessian(const Eigen::MatrixXd& Y, const Eigen::VectorXd& shift, std::vector<Eigen::MatrixXd>& blocks) const {
  const Eigen::Index n = Y.cols(), m = Y.rows(), nq = static_cast<Eigen::Index>(t_.size());
  // the dense basis at the quadrature times: H_c = D^T diag(a w) D + B^T diag(a dw qd) D + D^T
  // diag(a dw qd) B + B^T diag(a ddw qd^2 / 2) B, each a matrix product
  Eigen::MatrixXd B(nq, m), D(nq, m);
  Eigen::VectorXd c(nq), dc(nq), b, db;
  for (Eigen::Index j = 0; j < nq; ++j) {
    spline_.basis(t_[static_cast<size_t>(j)], b, db, &c[j], &dc[j]);
    B.row(j) = b.transpose();
    D.row(j) = db.transpose();
  }
  const Eigen::MatrixXd Q = B * Y, Qd = D * Y;
  blocks.assign(static_cast<size_t>(n), Eigen::MatrixXd::Zero(m, m));
  Eigen::VectorXd s0(nq), s1(nq), s2(nq);
  for (Eigen::Index col = 0; col < n; ++col) {
    for (Eigen::Index j = 0; j < nq; ++j) {
      double q = Q(j, col), qd = Qd(j, col);
      if (shift.size() == n) q += c[j] * shift[col], qd += dc[j] * shift[col];
      double w, dw, ddw;
      const int ci = static_cast<int>(col);
      if (np_vsa_ >= 0 && col >= np_vsa_ && !coordinates_.is_log(ci) && !(q > 0.0)) return false;  // outside the actuator map's domain
      if (!coordinates_.separable_weight(chain_, criterion_, ci, q, w, dw, ddw)) return false;
      const double a = w_[static_cast<size_t>(j)];
      s0[j] = a * w, s1[j] = a * dw * qd, s2[j] = a * 0.5 * ddw * qd * qd;  // d^2/dy dy of 1/2 w(q) qdot^2
    }
    Eigen::MatrixXd& H = blocks[static_cast<size_t>(col)];
    const Eigen::MatrixXd BtS1D = B.transpose() * s1.asDiagonal() * D;
    H.noalias() = D.transpose() * s0.asDiagonal() * D;
    H.noalias() += B.transpose() * s2.asDiagonal() * B;
    H += BtS1D + BtS1D.transpose();
  }
  return true;
}

}  // namespace bb::deform
