#include "deform/reduced_deformation.hpp"

namespace bb::deform {

ReducedDeformation::ReducedDeformation(const rikc::PlanarChain& chain, rikc::Criterion criterion, std::vector<double> times,
                                       std::vector<selfmotion::SelfMotionPath> node_paths, PathBoundary boundary,
                                       Eigen::VectorXd shift)
    : chain_(chain),
      spline_(std::move(times), boundary == PathBoundary::kPeriodic ? SplineEnds::kPeriodic : SplineEnds::kNotAKnot),
      cost_(chain, criterion, spline_),
      paths_(std::move(node_paths)),
      shift_(std::move(shift)) {
  const int m = spline_.independent_nodes();
  if (static_cast<int>(paths_.size()) != m)
    throw InvalidInput("deformation: expected " + std::to_string(m) + " node self-motion paths, got " +
                       std::to_string(paths_.size()));
  const int n = chain_.joint_coordinates();
  if (boundary == PathBoundary::kPeriodic && shift_.size() != n) shift_ = Eigen::VectorXd::Zero(n);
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

double ReducedDeformation::cost(const Eigen::VectorXd& u, Eigen::VectorXd* grad) const {
  const Eigen::MatrixXd Y = nodes(u);
  if (!grad) return cost_.evaluate(Y, shift_);
  Eigen::MatrixXd dY;
  const double G = cost_.evaluate(Y, shift_, &dY);
  grad->resize(variables());
  for (int v = 0; v < variables(); ++v) {
    const int i = variable_node_[static_cast<size_t>(v)];
    const Eigen::VectorXd dq = paths_[static_cast<size_t>(i)].derivative(u[v]);
    (*grad)[v] = dY.row(i).dot(dq.transpose());
  }
  return G;
}

bool ReducedDeformation::hessian(const Eigen::VectorXd& u, Eigen::MatrixXd& H) const {
  const Eigen::MatrixXd Y = nodes(u);
  std::vector<Eigen::MatrixXd> blocks;
  if (!cost_.hessian(Y, shift_, blocks)) return false;
  Eigen::MatrixXd dY;
  cost_.evaluate(Y, shift_, &dY);
  const int nv = variables();
  H.setZero(nv, nv);
  std::vector<Eigen::VectorXd> d1(static_cast<size_t>(nv));
  for (int v = 0; v < nv; ++v) d1[static_cast<size_t>(v)] = paths_[static_cast<size_t>(variable_node_[static_cast<size_t>(v)])].derivative(u[v]);
  for (int a = 0; a < nv; ++a)
    for (int b = 0; b < nv; ++b) {
      const int ia = variable_node_[static_cast<size_t>(a)], ib = variable_node_[static_cast<size_t>(b)];
      double h = 0.0;
      for (size_t c = 0; c < blocks.size(); ++c)
        h += blocks[c](ia, ib) * d1[static_cast<size_t>(a)][static_cast<Eigen::Index>(c)] * d1[static_cast<size_t>(b)][static_cast<Eigen::Index>(c)];
      H(a, b) = h;
    }
  for (int a = 0; a < nv; ++a) {
    const int i = variable_node_[static_cast<size_t>(a)];
    const Eigen::VectorXd d2 = paths_[static_cast<size_t>(i)].second_derivative(u[a]);
    H(a, a) += dY.row(i).dot(d2.transpose());
  }
  return true;
}

}  // namespace bb::deform
