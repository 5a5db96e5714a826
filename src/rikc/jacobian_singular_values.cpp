#include "rikc/jacobian_singular_values.hpp"

#include <Eigen/SVD>
#include <cmath>

namespace bb::rikc {

double relative_smallest_singular_value(const TaskJacobian& J) {
  if (J.rows() == 2) {
    const Eigen::Index n = J.cols();
    const double a = J.row(0).squaredNorm(), d = J.row(1).squaredNorm(), b = J.row(0).dot(J.row(1));
    double det = 0.0;  // det J J^T = the sum of the squared 2 x 2 minors (Cauchy-Binet)
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = i + 1; j < n; ++j) {
        const double minor = J(0, i) * J(1, j) - J(0, j) * J(1, i);
        det += minor * minor;
      }
    const double half_gap = 0.5 * (a - d);
    const double largest = 0.5 * (a + d) + std::sqrt(half_gap * half_gap + b * b);  // sigma_max^2
    return largest > 0.0 ? std::sqrt(det) / largest : 0.0;
  }
  const Eigen::JacobiSVD<TaskJacobian> svd(J);
  const auto& s = svd.singularValues();
  return s.size() > 0 && s[0] > 0.0 ? s[s.size() - 1] / s[0] : 0.0;
}

}  // namespace bb::rikc
