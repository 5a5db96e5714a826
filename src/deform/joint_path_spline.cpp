#include "deform/joint_path_spline.hpp"

#include <Eigen/SparseLU>
#include <algorithm>

#include "rikc/types.hpp"

namespace bb::deform {

struct JointPathSpline::Factors {
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> a, at;  // A and A^T
};

JointPathSpline::JointPathSpline(std::vector<double> times, SplineEnds ends) : t_(std::move(times)), ends_(ends) {
  const int k = nodes();
  if (k < 2 || (ends_ == SplineEnds::kPeriodic && k < 3))
    throw InvalidInput("deformation: a joint path needs at least 2 nodes (3 when periodic), got " + std::to_string(k));
  for (int i = 1; i < k; ++i)
    if (!(t_[static_cast<size_t>(i)] > t_[static_cast<size_t>(i - 1)]))
      throw InvalidInput("deformation: node times must increase");
  const int m = independent_nodes();
  // Node values y_i (i < k) as independent; for periodic, y_k = y_1 + shift.
  // Second derivatives: A M = R y (+ r shift), the spline equations times 6.
  std::vector<double> h(static_cast<size_t>(k - 1));
  for (int i = 0; i + 1 < k; ++i) h[static_cast<size_t>(i)] = t_[static_cast<size_t>(i + 1)] - t_[static_cast<size_t>(i)];
  auto H = [&](int i) { return h[static_cast<size_t>(i)]; };
  std::vector<Eigen::Triplet<double>> a, rr;  // duplicates are summed
  r_ = Eigen::VectorXd::Zero(m);
  if (ends_ == SplineEnds::kPeriodic) {
    // unknowns M_0..M_{k-2}, M_{k-1} = M_0; equation at knot i uses neighbours cyclically
    for (int i = 0; i < m; ++i) {
      const int ip = (i + 1) % m, im = (i - 1 + m) % m;
      const double hl = H(i == 0 ? k - 2 : i - 1), hr = H(i);
      a.emplace_back(i, im, hl);
      a.emplace_back(i, i, 2.0 * (hl + hr));
      a.emplace_back(i, ip, hr);
      // 6 [(y_{i+1} - y_i) / hr - (y_i - y_{i-1}) / hl], with y across the seam shifted
      rr.emplace_back(i, ip, 6.0 / hr);
      rr.emplace_back(i, i, -6.0 / hr - 6.0 / hl);
      rr.emplace_back(i, im, 6.0 / hl);
      if (i == m - 1) r_[i] += 6.0 / hr;  // the right neighbour across the seam is y_0 + shift
      if (i == 0) r_[i] -= 6.0 / hl;      // the left neighbour across the seam is y_{k-2} - shift
    }
  } else {
    for (int i = 1; i + 1 < k; ++i) {
      a.emplace_back(i, i - 1, H(i - 1));
      a.emplace_back(i, i, 2.0 * (H(i - 1) + H(i)));
      a.emplace_back(i, i + 1, H(i));
      rr.emplace_back(i, i + 1, 6.0 / H(i));
      rr.emplace_back(i, i, -6.0 / H(i) - 6.0 / H(i - 1));
      rr.emplace_back(i, i - 1, 6.0 / H(i - 1));
    }
    if (k == 2 || ends_ == SplineEnds::kNatural) {
      a.emplace_back(0, 0, 1.0);
      a.emplace_back(k - 1, k - 1, 1.0);
    } else if (k == 3) {  // not-a-knot on three nodes: the parabola, constant second derivative
      a.emplace_back(0, 0, 1.0), a.emplace_back(0, 1, -1.0);
      a.emplace_back(2, 2, 1.0), a.emplace_back(2, 1, -1.0);
    } else {  // continuous third derivative at the second and the second-to-last knot
      a.emplace_back(0, 0, -H(1)), a.emplace_back(0, 1, H(0) + H(1)), a.emplace_back(0, 2, -H(0));
      a.emplace_back(k - 1, k - 3, -H(k - 2)), a.emplace_back(k - 1, k - 2, H(k - 3) + H(k - 2));
      a.emplace_back(k - 1, k - 1, -H(k - 3));
    }
  }
  A_.resize(m, m);
  R_.resize(m, m);
  A_.setFromTriplets(a.begin(), a.end());
  R_.setFromTriplets(rr.begin(), rr.end());
  auto f = std::make_shared<Factors>();
  const Eigen::SparseMatrix<double> Ac = A_, At = Ac.transpose();
  f->a.compute(Ac);
  f->at.compute(At);
  if (f->a.info() != Eigen::Success || f->at.info() != Eigen::Success)
    throw InvalidInput("deformation: the spline equations are singular on these node times");
  lu_ = std::move(f);
}

LocalWeights JointPathSpline::local(double t) const {
  const int k = nodes();
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const int i = std::clamp(static_cast<int>(it - t_.begin()) - 1, 0, k - 2);
  const double h = t_[static_cast<size_t>(i + 1)] - t_[static_cast<size_t>(i)];
  const double u = t - t_[static_cast<size_t>(i)];
  // q = y_i + beta u + M_i u^2 / 2 + (M_{i+1} - M_i) u^3 / (6 h),
  // beta = (y_{i+1} - y_i) / h - h (2 M_i + M_{i+1}) / 6
  LocalWeights w;
  w.interval = i;
  w.a = i;
  w.seam = ends_ == SplineEnds::kPeriodic && i + 1 == k - 1;
  w.b = w.seam ? 0 : i + 1;
  w.cy0 = 1.0 - u / h, w.cy1 = u / h;
  w.cm0 = -h * u / 3.0 + u * u / 2.0 - u * u * u / (6.0 * h);
  w.cm1 = -h * u / 6.0 + u * u * u / (6.0 * h);
  w.dy0 = -1.0 / h, w.dy1 = 1.0 / h;
  w.dm0 = -h / 3.0 + u - u * u / (2.0 * h);
  w.dm1 = -h / 6.0 + u * u / (2.0 * h);
  return w;
}

Eigen::MatrixXd JointPathSpline::second_derivatives(const Eigen::MatrixXd& Y, const Eigen::VectorXd& shift) const {
  Eigen::MatrixXd rhs = R_ * Y;
  if (ends_ == SplineEnds::kPeriodic && shift.size() == Y.cols()) rhs.noalias() += r_ * shift.transpose();
  return lu_->a.solve(rhs);
}

void JointPathSpline::evaluate(const Eigen::MatrixXd& Y, const Eigen::MatrixXd& M, const Eigen::VectorXd& shift,
                               double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::VectorXd* qd) const {
  const LocalWeights w = local(t);
  q = (w.cy0 * Y.row(w.a) + w.cy1 * Y.row(w.b) + w.cm0 * M.row(w.a) + w.cm1 * M.row(w.b)).transpose();
  const bool shifted = w.seam && shift.size() == Y.cols();
  if (shifted) q += w.cy1 * shift;
  if (!qd) return;
  *qd = (w.dy0 * Y.row(w.a) + w.dy1 * Y.row(w.b) + w.dm0 * M.row(w.a) + w.dm1 * M.row(w.b)).transpose();
  if (shifted) *qd += w.dy1 * shift;
}

void JointPathSpline::add_through_second_derivatives(const Eigen::MatrixXd& dG_dM, Eigen::MatrixXd& dG_dY) const {
  const Eigen::MatrixXd z = lu_->at.solve(dG_dM);  // A^T z = dG/dM
  dG_dY.noalias() += R_.transpose() * z;
}

void JointPathSpline::basis(double t, Eigen::VectorXd& b, Eigen::VectorXd& db, double* c, double* dc) const {
  const int m = independent_nodes();
  const LocalWeights w = local(t);
  // rows a and b of S = A^-1 R: A^T z = e_a, then z^T R (and z^T r for the shift)
  Eigen::VectorXd e = Eigen::VectorXd::Zero(m);
  e[w.a] = 1.0;
  const Eigen::VectorXd za = lu_->at.solve(e);
  e[w.a] = 0.0;
  e[w.b] = 1.0;
  const Eigen::VectorXd zb = lu_->at.solve(e);
  const Eigen::VectorXd sa = R_.transpose() * za, sb = R_.transpose() * zb;
  b = w.cm0 * sa + w.cm1 * sb;
  db = w.dm0 * sa + w.dm1 * sb;
  b[w.a] += w.cy0;
  db[w.a] += w.dy0;
  double cs = w.cm0 * za.dot(r_) + w.cm1 * zb.dot(r_), dcs = w.dm0 * za.dot(r_) + w.dm1 * zb.dot(r_);
  b[w.b] += w.cy1;
  db[w.b] += w.dy1;
  if (w.seam) cs += w.cy1, dcs += w.dy1;  // y_k = y_0 + shift
  if (c) *c = cs;
  if (dc) *dc = dcs;
}

}  // namespace bb::deform
