#include "deform/path_cost.hpp"

#include <cmath>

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

PathCost::PathCost(const rikc::PlanarChain& chain, rikc::Criterion criterion, const JointPathSpline& spline, int gauss_points)
    : chain_(chain), criterion_(criterion) {
  std::vector<double> gx, gw;
  gauss_legendre(gauss_points, gx, gw);
  const auto& knots = spline.times();
  for (size_t i = 0; i + 1 < knots.size(); ++i) {
    const double a = knots[i], b = knots[i + 1];
    for (size_t g = 0; g < gx.size(); ++g) {
      t_.push_back(0.5 * (a + b) + 0.5 * (b - a) * gx[g]);
      w_.push_back(0.5 * (b - a) * gw[g]);
    }
  }
  const auto nq = static_cast<Eigen::Index>(t_.size());
  B_.resize(nq, spline.independent_nodes());
  D_.resize(nq, spline.independent_nodes());
  c_.resize(nq);
  dc_.resize(nq);
  Eigen::VectorXd b, db;
  for (Eigen::Index j = 0; j < nq; ++j) {
    spline.basis(t_[static_cast<size_t>(j)], b, db, &c_[j], &dc_[j]);
    B_.row(j) = b.transpose();
    D_.row(j) = db.transpose();
  }
}

double PathCost::evaluate(const Eigen::MatrixXd& Y, const Eigen::VectorXd& shift, Eigen::MatrixXd* dG_dY) const {
  const Eigen::Index n = Y.cols();
  const Eigen::MatrixXd Q = B_ * Y, Qd = D_ * Y;  // q and qdot at the quadrature times (rows)
  if (dG_dY) dG_dY->setZero(Y.rows(), n);
  double G = 0.0;
  JointMatrix W;
  JointVector q(n), qd(n), g;
  for (Eigen::Index j = 0; j < Q.rows(); ++j) {
    q = Q.row(j).transpose();
    qd = Qd.row(j).transpose();
    if (shift.size() == n) {
      q += c_[j] * shift;
      qd += dc_[j] * shift;
    }
    rikc::weighting_matrix(chain_, criterion_, q, W);
    const JointVector Wqd = W * qd;
    G += w_[static_cast<size_t>(j)] * 0.5 * qd.dot(Wqd);  // (3.2)
    if (!dG_dY) continue;
    rikc::weighting_gradient(chain_, criterion_, q, qd, g);
    dG_dY->noalias() += w_[static_cast<size_t>(j)] * (D_.row(j).transpose() * Wqd.transpose() +
                                                      0.5 * B_.row(j).transpose() * g.transpose());
  }
  return G;
}

bool PathCost::hessian(const Eigen::MatrixXd& Y, const Eigen::VectorXd& shift, std::vector<Eigen::MatrixXd>& blocks) const {
  const Eigen::Index n = Y.cols(), m = Y.rows();
  const Eigen::MatrixXd Q = B_ * Y, Qd = D_ * Y;
  blocks.assign(static_cast<size_t>(n), Eigen::MatrixXd::Zero(m, m));
  for (Eigen::Index c = 0; c < n; ++c) {
    Eigen::MatrixXd& H = blocks[static_cast<size_t>(c)];
    for (Eigen::Index j = 0; j < Q.rows(); ++j) {
      double q = Q(j, c), qd = Qd(j, c);
      if (shift.size() == n) q += c_[j] * shift[c], qd += dc_[j] * shift[c];
      double w, dw, ddw;
      if (!rikc::separable_weight(chain_, criterion_, static_cast<int>(c), q, w, dw, ddw)) return false;
      const double a = w_[static_cast<size_t>(j)];
      const auto b = B_.row(j).transpose(), d = D_.row(j).transpose();
      // d^2/dy dy of 1/2 w(q) qdot^2
      H.noalias() += a * (w * d * d.transpose() + dw * qd * (b * d.transpose() + d * b.transpose()) +
                          0.5 * ddw * qd * qd * b * b.transpose());
    }
  }
  return true;
}

}  // namespace bb::deform
