#include "deform/sparse_deformation.hpp"

#include <algorithm>

#include "rikc/actuator_map.hpp"

namespace bb::deform {
namespace {
constexpr double kUnbounded = 1e19;  // Ipopt's infinity
}

std::vector<int> SparseDeformation::kkt_groups() const {
  std::vector<int> group(static_cast<size_t>(variables() + constraints()));
  for (int s = 0; s < m_; ++s)
    if (var_[static_cast<size_t>(s)] >= 0) group[static_cast<size_t>(var_[static_cast<size_t>(s)])] = s;
  for (int r = 0; r < m_; ++r)
    for (int c = 0; c < n_; ++c) {
      group[static_cast<size_t>(mi(r, c))] = r;
      group[static_cast<size_t>(variables() + r * n_ + c)] = r;  // the spline equation of knot r, coordinate c
    }
  return group;
}

int SparseDeformation::hessian_entry(int row, int col) {
  if (row < col) std::swap(row, col);
  const long long key = static_cast<long long>(row) * variables() + col;
  const auto [it, inserted] = index_.try_emplace(key, static_cast<int>(hess_row_.size()));
  if (inserted) {
    hess_row_.push_back(row);
    hess_col_.push_back(col);
  }
  return it->second;
}

SparseDeformation::SparseDeformation(const ReducedDeformation& problem) : problem_(problem) {
  if (!problem.separable())
    throw InvalidInput("deformation: the sparse form needs a separable weighting matrix W (rikc::separable_weight)");
  const JointPathSpline& spline = problem.spline();
  m_ = spline.independent_nodes();
  n_ = problem.chain().joint_coordinates();
  nu_ = problem.variables();
  var_.resize(static_cast<size_t>(m_));
  for (int i = 0; i < m_; ++i) var_[static_cast<size_t>(i)] = problem.variable_of_node(i);
  // the Jacobian of A M - R y(u) - r shift^T
  const auto& A = spline.knot_matrix();
  const auto& R = spline.node_matrix();
  for (int r = 0; r < m_; ++r)
    for (int c = 0; c < n_; ++c) {
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(A, r); it; ++it) {
        jac_row_.push_back(r * n_ + c);
        jac_col_.push_back(mi(static_cast<int>(it.col()), c));
        jac_coef_.push_back(it.value());
        jac_node_.push_back(-1);
        jac_coord_.push_back(c);
      }
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(R, r); it; ++it) {
        const int s = static_cast<int>(it.col());
        if (var_[static_cast<size_t>(s)] < 0) continue;
        jac_row_.push_back(r * n_ + c);
        jac_col_.push_back(var_[static_cast<size_t>(s)]);
        jac_coef_.push_back(-it.value());
        jac_node_.push_back(s);
        jac_coord_.push_back(c);
      }
    }
  // the Hessian: every pair of variables that share a knot interval
  const int k = spline.nodes();
  interval_entries_.resize(static_cast<size_t>(k - 1));
  for (int i = 0; i + 1 < k; ++i) {
    const LocalWeights l = spline.local(0.5 * (spline.times()[static_cast<size_t>(i)] + spline.times()[static_cast<size_t>(i + 1)]));
    const int node[2] = {l.a, l.b};  // distinct: k >= 3 when periodic, so no interval has one node twice
    auto& e = interval_entries_[static_cast<size_t>(i)];
    e.assign(static_cast<size_t>(4 + 8 * n_), -1);
    for (int p = 0; p < 2; ++p)
      for (int q = 0; q <= p; ++q) {
        const int vp = var_[static_cast<size_t>(node[p])], vq = var_[static_cast<size_t>(node[q])];
        if (vp >= 0 && vq >= 0) e[static_cast<size_t>(2 * p + q)] = hessian_entry(vp, vq);
      }
    for (int p = 0; p < 2; ++p)
      for (int q = 0; q < 2; ++q)
        for (int c = 0; c < n_; ++c) {
          const int vp = var_[static_cast<size_t>(node[p])];
          if (vp >= 0) e[static_cast<size_t>(4 + (2 * p + q) * n_ + c)] = hessian_entry(mi(node[q], c), vp);
          if (q <= p) e[static_cast<size_t>(4 + 4 * n_ + (2 * p + q) * n_ + c)] = hessian_entry(mi(node[p], c), mi(node[q], c));
        }
  }
  diagonal_.assign(static_cast<size_t>(m_), -1);
  for (int s = 0; s < m_; ++s)
    if (var_[static_cast<size_t>(s)] >= 0) diagonal_[static_cast<size_t>(s)] = hessian_entry(var_[static_cast<size_t>(s)], var_[static_cast<size_t>(s)]);
  index_ = {};
}

void SparseDeformation::bounds(Eigen::VectorXd& lower, Eigen::VectorXd& upper) const {
  Eigen::VectorXd lu, uu;
  problem_.bounds(lu, uu);
  lower = Eigen::VectorXd::Constant(variables(), -kUnbounded);
  upper = Eigen::VectorXd::Constant(variables(), kUnbounded);
  lower.head(nu_) = lu;
  upper.head(nu_) = uu;
}

Eigen::VectorXd SparseDeformation::initial() const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(variables());
  const Eigen::MatrixXd Y = problem_.spline_nodes(x.head(nu_));
  const Eigen::MatrixXd M = problem_.spline().second_derivatives(Y, problem_.shift());
  for (int s = 0; s < m_; ++s)
    for (int c = 0; c < n_; ++c) x[mi(s, c)] = M(s, c);
  return x;
}

void SparseDeformation::nodes(const Eigen::Ref<const Eigen::VectorXd>& x, NodeState& st) const {
  st.Y.resize(m_, n_);
  st.D1.setZero(m_, n_);
  st.D2.setZero(m_, n_);
  for (int s = 0; s < m_; ++s) {
    const int v = var_[static_cast<size_t>(s)];
    const auto& path = problem_.node_path(s);
    const double psi = v < 0 ? 0.0 : x[v];
    const Eigen::VectorXd q = path.configuration(psi);
    st.Y.row(s) = q.transpose();
    if (v < 0) continue;
    Eigen::VectorXd d1 = path.derivative(psi), d2 = path.second_derivative(psi);
    problem_.coordinates().curve_to_spline(q, d1, d2);
    st.D1.row(s) = d1.transpose();
    st.D2.row(s) = d2.transpose();
  }
  st.Y = problem_.coordinates().to_spline(st.Y);
}

namespace {
// one coordinate at one quadrature point: z = (y_a, y_b, M_a, M_b) with weights alpha (value)
// and beta (slope)
struct Point {
  double alpha[4], beta[4], z[4];
  double q = 0.0, qd = 0.0;
};
Point at(const LocalWeights& l, const Eigen::Ref<const Eigen::VectorXd>& x, const SparseDeformation::NodeState& st, int c, int n, int nu,
         const Eigen::VectorXd& shift) {
  Point p{{l.cy0, l.cy1, l.cm0, l.cm1}, {l.dy0, l.dy1, l.dm0, l.dm1}, {}, 0.0, 0.0};
  p.z[0] = st.Y(l.a, c);
  p.z[1] = st.Y(l.b, c) + (l.seam && shift.size() == n ? shift[c] : 0.0);
  p.z[2] = x[nu + l.a * n + c];
  p.z[3] = x[nu + l.b * n + c];
  for (int i = 0; i < 4; ++i) p.q += p.alpha[i] * p.z[i], p.qd += p.beta[i] * p.z[i];
  return p;
}
}  // namespace

double SparseDeformation::objective(const Eigen::Ref<const Eigen::VectorXd>& x, const NodeState& st, double* grad) const {
  const PathCost& cost = problem_.path_cost();
  const auto& lw = cost.local_weights();
  const auto& w = cost.weights();
  Eigen::MatrixXd gY;
  if (grad) {
    std::fill(grad, grad + variables(), 0.0);
    gY.setZero(m_, n_);
  }
  double G = 0.0;
  for (size_t j = 0; j < lw.size(); ++j)
    for (int c = 0; c < n_; ++c) {
      const Point p = at(lw[j], x, st, c, n_, nu_, problem_.shift());
      double wc, dw, ddw;
      cost.coordinates().separable_weight(problem_.chain(), cost.criterion(), c, p.q, wc, dw, ddw);
      G += w[j] * 0.5 * wc * p.qd * p.qd;  // (3.2), W diagonal
      if (!grad) continue;
      const double gq = w[j] * 0.5 * dw * p.qd * p.qd, gqd = w[j] * wc * p.qd;
      gY(lw[j].a, c) += gq * p.alpha[0] + gqd * p.beta[0];
      gY(lw[j].b, c) += gq * p.alpha[1] + gqd * p.beta[1];
      grad[mi(lw[j].a, c)] += gq * p.alpha[2] + gqd * p.beta[2];
      grad[mi(lw[j].b, c)] += gq * p.alpha[3] + gqd * p.beta[3];
    }
  if (grad)
    for (int s = 0; s < m_; ++s)
      if (const int v = var_[static_cast<size_t>(s)]; v >= 0) grad[v] = gY.row(s).dot(st.D1.row(s));
  return G;
}

void SparseDeformation::constraint_values(const Eigen::Ref<const Eigen::VectorXd>& x, const NodeState& st,
                                          double* g) const {
  const JointPathSpline& spline = problem_.spline();
  Eigen::MatrixXd M(m_, n_);
  for (int s = 0; s < m_; ++s)
    for (int c = 0; c < n_; ++c) M(s, c) = x[mi(s, c)];
  Eigen::MatrixXd res = spline.knot_matrix() * M - spline.node_matrix() * st.Y;
  if (spline.ends() == SplineEnds::kPeriodic && problem_.shift().size() == n_)
    res.noalias() -= spline.shift_vector() * problem_.shift().transpose();
  for (int r = 0; r < m_; ++r)
    for (int c = 0; c < n_; ++c) g[r * n_ + c] = res(r, c);
}

void SparseDeformation::jacobian_values(const NodeState& st, double* values) const {
  for (size_t e = 0; e < jac_coef_.size(); ++e)
    values[e] = jac_node_[e] < 0 ? jac_coef_[e] : jac_coef_[e] * st.D1(jac_node_[e], jac_coord_[e]);
}

void SparseDeformation::hessian_values(const Eigen::Ref<const Eigen::VectorXd>& x, const NodeState& st, double sigma,
                                       const double* lambda, double* values) const {
  std::fill(values, values + hess_row_.size(), 0.0);
  const PathCost& cost = problem_.path_cost();
  const auto& lw = cost.local_weights();
  const auto& w = cost.weights();
  Eigen::MatrixXd gY = Eigen::MatrixXd::Zero(m_, n_);
  for (size_t j = 0; j < lw.size(); ++j) {
    const LocalWeights& l = lw[j];
    const int node[2] = {l.a, l.b};
    const auto& e = interval_entries_[static_cast<size_t>(l.interval)];
    for (int c = 0; c < n_; ++c) {
      const Point p = at(l, x, st, c, n_, nu_, problem_.shift());
      double wc, dw, ddw;
      cost.coordinates().separable_weight(problem_.chain(), cost.criterion(), c, p.q, wc, dw, ddw);
      const double a = w[j];
      gY(l.a, c) += a * (wc * p.qd * p.beta[0] + 0.5 * dw * p.qd * p.qd * p.alpha[0]);
      gY(l.b, c) += a * (wc * p.qd * p.beta[1] + 0.5 * dw * p.qd * p.qd * p.alpha[1]);
      // d^2/dz dz of 1/2 w(q) qdot^2, q = alpha.z, qdot = beta.z
      double Hz[4][4];
      for (int r = 0; r < 4; ++r)
        for (int s = 0; s < 4; ++s)
          Hz[r][s] = sigma * a *
                     (wc * p.beta[r] * p.beta[s] + dw * p.qd * (p.alpha[r] * p.beta[s] + p.beta[r] * p.alpha[s]) +
                      0.5 * ddw * p.qd * p.qd * p.alpha[r] * p.alpha[s]);
      for (int pp = 0; pp < 2; ++pp)
        for (int q = 0; q <= pp; ++q)
          if (const int idx = e[static_cast<size_t>(2 * pp + q)]; idx >= 0)
            values[idx] += Hz[pp][q] * st.D1(node[pp], c) * st.D1(node[q], c);
      for (int pp = 0; pp < 2; ++pp)
        for (int q = 0; q < 2; ++q)
          if (const int idx = e[static_cast<size_t>(4 + (2 * pp + q) * n_ + c)]; idx >= 0)
            values[idx] += Hz[pp][2 + q] * st.D1(node[pp], c);
      for (int pp = 0; pp < 2; ++pp)
        for (int q = 0; q <= pp; ++q)
          values[e[static_cast<size_t>(4 + 4 * n_ + (2 * pp + q) * n_ + c)]] +=
              Hz[2 + pp][2 + q];
    }
  }
  // the curvature of the self-motion paths: sigma dG/dy . d^2y/du^2, and the constraints' -R d^2y/du^2
  Eigen::MatrixXd Lam(m_, n_);
  for (int r = 0; r < m_; ++r)
    for (int c = 0; c < n_; ++c) Lam(r, c) = lambda ? lambda[r * n_ + c] : 0.0;
  const Eigen::MatrixXd RtL = problem_.spline().node_matrix().transpose() * Lam;
  for (int s = 0; s < m_; ++s)
    if (const int idx = diagonal_[static_cast<size_t>(s)]; idx >= 0)
      values[idx] += (sigma * gY.row(s) - RtL.row(s)).dot(st.D2.row(s));
}

}  // namespace bb::deform
