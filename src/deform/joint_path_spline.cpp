#include "deform/joint_path_spline.hpp"

#include <Eigen/LU>
#include <algorithm>

#include "rikc/types.hpp"

namespace bb::deform {

JointPathSpline::JointPathSpline(std::vector<double> times, SplineEnds ends) : t_(std::move(times)), ends_(ends) {
  const int k = nodes();
  if (k < 2 || (ends_ == SplineEnds::kPeriodic && k < 3))
    throw InvalidInput("deformation: a joint path needs at least 2 nodes (3 when periodic), got " + std::to_string(k));
  for (int i = 1; i < k; ++i)
    if (!(t_[static_cast<size_t>(i)] > t_[static_cast<size_t>(i - 1)]))
      throw InvalidInput("deformation: node times must increase");
  const int m = independent_nodes();
  // Node values y_i (i < k) as independent; for periodic, y_k = y_1 + shift.
  // Second derivatives: A M = R y (+ r shift).
  std::vector<double> h(static_cast<size_t>(k - 1));
  for (int i = 0; i + 1 < k; ++i) h[static_cast<size_t>(i)] = t_[static_cast<size_t>(i + 1)] - t_[static_cast<size_t>(i)];
  auto H = [&](int i) { return h[static_cast<size_t>(i)]; };
  if (ends_ == SplineEnds::kPeriodic) {
    // unknowns M_0..M_{k-2}, M_{k-1} = M_0; equation at knot i uses neighbours cyclically
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, m), R = Eigen::MatrixXd::Zero(m, m);
    Eigen::VectorXd r = Eigen::VectorXd::Zero(m);
    for (int i = 0; i < m; ++i) {
      const int ip = (i + 1) % m, im = (i - 1 + m) % m;
      const double hl = H(i == 0 ? k - 2 : i - 1), hr = H(i);
      A(i, im) += hl;
      A(i, i) += 2.0 * (hl + hr);
      A(i, ip) += hr;
      // 6 [(y_{i+1} - y_i) / hr - (y_i - y_{i-1}) / hl], with y across the seam shifted
      R(i, ip) += 6.0 / hr;
      R(i, i) -= 6.0 / hr + 6.0 / hl;
      R(i, im) += 6.0 / hl;
      if (i == m - 1) r[i] += 6.0 / hr;  // the right neighbour across the seam is y_0 + shift
      if (i == 0) r[i] -= 6.0 / hl;      // the left neighbour across the seam is y_{k-2} - shift
    }
    const auto lu = A.partialPivLu();
    S_ = lu.solve(R);
    S_shift_ = lu.solve(r);
    return;
  }
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(k, k), R = Eigen::MatrixXd::Zero(k, k);
  for (int i = 1; i + 1 < k; ++i) {
    A(i, i - 1) = H(i - 1);
    A(i, i) = 2.0 * (H(i - 1) + H(i));
    A(i, i + 1) = H(i);
    R(i, i + 1) = 6.0 / H(i);
    R(i, i) = -6.0 / H(i) - 6.0 / H(i - 1);
    R(i, i - 1) = 6.0 / H(i - 1);
  }
  if (k == 2 || ends_ == SplineEnds::kNatural) {
    A(0, 0) = 1.0;
    A(k - 1, k - 1) = 1.0;
  } else if (k == 3) {  // not-a-knot on three nodes: the parabola, constant second derivative
    A(0, 0) = 1.0, A(0, 1) = -1.0;
    A(2, 2) = 1.0, A(2, 1) = -1.0;
  } else {  // continuous third derivative at the second and the second-to-last knot
    A(0, 0) = -H(1), A(0, 1) = H(0) + H(1), A(0, 2) = -H(0);
    A(k - 1, k - 3) = -H(k - 2), A(k - 1, k - 2) = H(k - 3) + H(k - 2), A(k - 1, k - 1) = -H(k - 3);
  }
  S_ = A.partialPivLu().solve(R);
  S_shift_ = Eigen::VectorXd::Zero(k);
}

void JointPathSpline::basis(double t, Eigen::VectorXd& b, Eigen::VectorXd& db, double* c, double* dc) const {
  const int k = nodes(), m = independent_nodes();
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const int i = std::clamp(static_cast<int>(it - t_.begin()) - 1, 0, k - 2);
  const double h = t_[static_cast<size_t>(i + 1)] - t_[static_cast<size_t>(i)];
  const double u = t - t_[static_cast<size_t>(i)];
  // q = y_i + beta u + M_i u^2 / 2 + (M_{i+1} - M_i) u^3 / (6 h),
  // beta = (y_{i+1} - y_i) / h - h (2 M_i + M_{i+1}) / 6
  const bool periodic = ends_ == SplineEnds::kPeriodic;
  const int i1 = periodic ? (i + 1) % m : i + 1;
  const int j1 = periodic ? (i + 1 == k - 1 ? 0 : i + 1) : i + 1;  // row of M_{i+1}
  const double cy0 = 1.0 - u / h, cy1 = u / h;                      // weights of y_i, y_{i+1}
  const double cm0 = -h * u / 3.0 + u * u / 2.0 - u * u * u / (6.0 * h);
  const double cm1 = -h * u / 6.0 + u * u * u / (6.0 * h);
  const double dy0 = -1.0 / h, dy1 = 1.0 / h;
  const double dm0 = -h / 3.0 + u - u * u / (2.0 * h);
  const double dm1 = -h / 6.0 + u * u / (2.0 * h);
  b = cm0 * S_.row(i).transpose() + cm1 * S_.row(j1).transpose();
  db = dm0 * S_.row(i).transpose() + dm1 * S_.row(j1).transpose();
  b[i] += cy0;
  db[i] += dy0;
  b[i1] += cy1;
  db[i1] += dy1;
  double cs = cm0 * S_shift_[i] + cm1 * S_shift_[j1], dcs = dm0 * S_shift_[i] + dm1 * S_shift_[j1];
  if (periodic && i + 1 == k - 1) cs += cy1, dcs += dy1;  // y_{k} = y_0 + shift
  if (c) *c = cs;
  if (dc) *dc = dcs;
}

}  // namespace bb::deform
