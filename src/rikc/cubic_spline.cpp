#include "rikc/cubic_spline.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "rikc/types.hpp"

namespace bb::rikc {

CubicSpline::CubicSpline(Eigen::MatrixXd values, SplineEnd end) : values_(std::move(values)) {
  const Eigen::Index n = values_.rows();
  if (n < 2) throw InvalidInput("spline: expected at least 2 waypoints, got " + std::to_string(n));
  if (!values_.allFinite()) throw InvalidInput("spline: waypoints must be finite numbers");
  h_ = 1.0 / static_cast<double>(n - 1);
  second_ = Eigen::MatrixXd::Zero(n, values_.cols());
  if (end == SplineEnd::kPeriodic) {
    periodic();
    return;
  }
  if (n == 2) return;  // a straight line under either end condition
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, values_.cols());
  for (Eigen::Index i = 1; i + 1 < n; ++i) {
    a(i, i - 1) = 1.0;
    a(i, i) = 4.0;
    a(i, i + 1) = 1.0;
    rhs.row(i) = 6.0 / (h_ * h_) * (values_.row(i + 1) - 2.0 * values_.row(i) + values_.row(i - 1));
  }
  if (end == SplineEnd::kNatural) {
    a(0, 0) = 1.0;
    a(n - 1, n - 1) = 1.0;
  } else if (n == 3) {  // not-a-knot on 3 points: the interpolating parabola, constant second derivative
    a(0, 0) = 1.0, a(0, 1) = -1.0;
    a(2, 2) = 1.0, a(2, 1) = -1.0;
  } else {  // continuous third derivative at the second and the second-to-last knot
    a(0, 0) = 1.0, a(0, 1) = -2.0, a(0, 2) = 1.0;
    a(n - 1, n - 1) = 1.0, a(n - 1, n - 2) = -2.0, a(n - 1, n - 3) = 1.0;
  }
  second_ = a.partialPivLu().solve(rhs);
}

// Periodic ends: the m = N - 1 distinct knots on a circle, M_{i-1} + 4 M_i + M_{i+1} =
// 6 (y_{i+1} - 2 y_i + y_{i-1}) / h^2 with indices modulo m (a cyclic tridiagonal system, strictly
// diagonally dominant), and M_{N-1} = M_0.
void CubicSpline::periodic() {
  const Eigen::Index n = values_.rows();
  if (n < 3) throw InvalidInput("spline: periodic end conditions need at least 3 waypoints (the last repeating the first), got " + std::to_string(n));
  const double scale = std::max(1.0, values_.cwiseAbs().maxCoeff());
  const double gap = (values_.row(n - 1) - values_.row(0)).cwiseAbs().maxCoeff();
  if (gap > 1e-12 * scale) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g", gap);
    throw InvalidInput(std::string("spline: periodic end conditions need the last waypoint equal to the first (they differ by ") +
                       buf + ")");
  }
  values_.row(n - 1) = values_.row(0);  // closed exactly, so that x(1) = x(0)
  const Eigen::Index m = n - 1;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m, m);
  Eigen::MatrixXd rhs(m, values_.cols());
  for (Eigen::Index i = 0; i < m; ++i) {
    const Eigen::Index prev = (i + m - 1) % m, next = (i + 1) % m;
    a(i, prev) += 1.0;
    a(i, i) += 4.0;
    a(i, next) += 1.0;
    rhs.row(i) = 6.0 / (h_ * h_) * (values_.row(next) - 2.0 * values_.row(i) + values_.row(prev));
  }
  second_.topRows(m) = a.partialPivLu().solve(rhs);
  second_.row(m) = second_.row(0);
}

void CubicSpline::evaluate(double t, double* value, double* derivative) const {
  const Eigen::Index n = values_.rows();
  const auto i = std::clamp<Eigen::Index>(static_cast<Eigen::Index>(std::floor(t / h_)), 0, n - 2);
  const double u = t - static_cast<double>(i) * h_;
  for (Eigen::Index k = 0; k < values_.cols(); ++k) {
    const double y0 = values_(i, k), y1 = values_(i + 1, k);
    const double m0 = second_(i, k), m1 = second_(i + 1, k);
    const double b = (y1 - y0) / h_ - h_ * (2.0 * m0 + m1) / 6.0;
    const double c3 = (m1 - m0) / (6.0 * h_);
    if (value) value[k] = y0 + u * (b + u * (0.5 * m0 + u * c3));
    if (derivative) derivative[k] = b + u * (m0 + 3.0 * u * c3);
  }
}

}  // namespace bb::rikc
