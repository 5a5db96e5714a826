#include "deform/reduced_deformation.hpp"

namespace bb::deform {

ReducedDeformation::ReducedDeformation(const rikc::PlanarChain& chain, rikc::Criterion criterion, std::vector<double> times,
                                       std::vector<selfmotion::SelfMotionPath> node_paths, PathBoundary boundary,
                                       Eigen::VectorXd shift, ComplianceSpline compliance)
    : chain_(chain),
      spline_(std::move(times), boundary == PathBoundary::kPeriodic ? SplineEnds::kPeriodic : SplineEnds::kNotAKnot),
      cost_(chain, criterion, spline_, 4, SplineCoordinates(chain, compliance)),
      paths_(std::move(node_paths)),
      shift_(std::move(shift)) {
  const int m = spline_.independent_nodes();
  if (static_cast<int>(paths_.size()) != m)
    throw InvalidInput("deformation: expected " + std::to_string(m) + " node self-motion paths, got " +
                       std::to_string(paths_.size()));
  const int n = chain_.joint_coordinates();
  if (boundary == PathBoundary::kPeriodic && shift_.size() != n) shift_ = Eigen::VectorXd::Zero(n);
  if (shift_.size() == n) (void)coordinates().shift_to_spline(shift_);  // throws where a compliance would wind
  node_variable_.assign(static_cast<size_t>(m), -1);
  for (int i = 0; i < m; ++i) {
    const bool fixed = (i == 0 && holds_end(boundary, 0)) || (i == m - 1 && holds_end(boundary, 1));
    if (fixed) continue;
    node_variable_[static_cast<size_t>(i)] = static_cast<int>(variable_node_.size());
    variable_node_.push_back(i);
  }
}

void ReducedDeformation::bounds(Eigen::VectorXd& lower, Eigen::VectorXd& upper) const {
  lower.resize(variables());
  upper.resize(variables());
  for (int v = 0; v < variables(); ++v) {
    const auto& p = paths_[static_cast<size_t>(variable_node_[static_cast<size_t>(v)])];
    lower[v] = p.closed() ? -1e19 : p.lower_bound();  // a closed path has no bound: psi runs on
    upper[v] = p.closed() ? 1e19 : p.upper_bound();
  }
}

bool ReducedDeformation::separable() const {
  const JointVector q = paths_.front().configuration(0.0);
  for (int c = 0; c < chain_.joint_coordinates(); ++c) {
    double w, dw, ddw;
    if (!rikc::separable_weight(chain_, cost_.criterion(), c, q[c], w, dw, ddw)) return false;
  }
  return true;
}

double ReducedDeformation::psi_of(int node, const Eigen::VectorXd& u) const {
  const int v = node_variable_[static_cast<size_t>(node)];
  return v < 0 ? 0.0 : u[v];
}

Eigen::MatrixXd ReducedDeformation::nodes(const Eigen::VectorXd& u) const {
  const int m = spline_.independent_nodes(), n = chain_.joint_coordinates();
  Eigen::MatrixXd Y(m, n);
  for (int i = 0; i < m; ++i) Y.row(i) = Eigen::VectorXd(paths_[static_cast<size_t>(i)].configuration(psi_of(i, u))).transpose();
  return Y;
}

void ReducedDeformation::node_derivatives(int v, const Eigen::VectorXd& u, const Eigen::MatrixXd& Q, Eigen::VectorXd& d1,
                                          Eigen::VectorXd& d2) const {
  const int i = variable_node_[static_cast<size_t>(v)];
  const auto& p = paths_[static_cast<size_t>(i)];
  d1 = p.derivative(u[v]);
  d2 = p.second_derivative(u[v]);
  coordinates().curve_to_spline(Q.row(i).transpose(), d1, d2);
}

double ReducedDeformation::cost(const Eigen::VectorXd& u, Eigen::VectorXd* grad) const {
  const Eigen::MatrixXd Q = nodes(u);
  const Eigen::MatrixXd Y = coordinates().to_spline(Q);
  if (!grad) return cost_.evaluate(Y, shift_);
  Eigen::MatrixXd dY;
  const double G = cost_.evaluate(Y, shift_, &dY);
  grad->resize(variables());
  Eigen::VectorXd d1, d2;
  for (int v = 0; v < variables(); ++v) {
    node_derivatives(v, u, Q, d1, d2);
    (*grad)[v] = dY.row(variable_node_[static_cast<size_t>(v)]).dot(d1.transpose());
  }
  return G;
}

bool ReducedDeformation::hessian(const Eigen::VectorXd& u, Eigen::MatrixXd& H) const {
  const Eigen::MatrixXd Q = nodes(u);
  const Eigen::MatrixXd Y = coordinates().to_spline(Q);
  std::vector<Eigen::MatrixXd> blocks;
  if (!cost_.hessian(Y, shift_, blocks)) return false;
  Eigen::MatrixXd dY;
  cost_.evaluate(Y, shift_, &dY);
  const int nv = variables();
  H.setZero(nv, nv);
  std::vector<Eigen::VectorXd> d1(static_cast<size_t>(nv)), d2(static_cast<size_t>(nv));
  for (int v = 0; v < nv; ++v) node_derivatives(v, u, Q, d1[static_cast<size_t>(v)], d2[static_cast<size_t>(v)]);
  for (int a = 0; a < nv; ++a)
    for (int b = 0; b < nv; ++b) {
      const int ia = variable_node_[static_cast<size_t>(a)], ib = variable_node_[static_cast<size_t>(b)];
      double h = 0.0;
      for (size_t c = 0; c < blocks.size(); ++c)
        h += blocks[c](ia, ib) * d1[static_cast<size_t>(a)][static_cast<Eigen::Index>(c)] * d1[static_cast<size_t>(b)][static_cast<Eigen::Index>(c)];
      H(a, b) = h;
    }
  for (int a = 0; a < nv; ++a)
    H(a, a) += dY.row(variable_node_[static_cast<size_t>(a)]).dot(d2[static_cast<size_t>(a)].transpose());
  return true;
}

}  // namespace bb::deform
