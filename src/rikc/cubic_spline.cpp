#include "rikc/cubic_spline.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "rikc/types.hpp"

namespace bb::rikc {

CubicSpline::CubicSpline(Eigen::MatrixXd values, SplineEnd end) : values_(std::move(values)) {
  const Eigen::Index n = values_.rows();
  if (n < 2) throw InvalidInput("spline: expected at least 2 waypoints, got " + std::to_string(n));
  if (!values_.allFinite()) throw InvalidInput("spline: waypoints must be finite numbers");
  h_ = 1.0 / static_cast<double>(n - 1);
  second_ = Eigen::MatrixXd::Zero(n, values_.cols());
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
