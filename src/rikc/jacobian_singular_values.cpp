#include "rikc/jacobian_singular_values.hpp"

#include <Eigen/SVD>
#include <cmath>

namespace bb::rikc {

double relative_smallest_singular_value(const TaskJacobian& J) {
  if (J.rows() == 2) {
    // the ratio does not depend on the scale: J scaled by a power of two (exactly) to entries of
    // magnitude below 1, so that the fourth powers below neither overflow nor underflow
    if (!J.allFinite()) return 0.0;
    const double largest_entry = J.cwiseAbs().maxCoeff();
    if (!(largest_entry > 0.0)) return 0.0;  // J = 0
    int exponent = 0;
    (void)std::frexp(largest_entry, &exponent);
    const double scale = std::ldexp(1.0, -exponent);
    const Eigen::Index n = J.cols();
    double a = 0.0, b = 0.0, d = 0.0, det = 0.0;  // J J^T = [a b; b d]; det J J^T = the sum of the squared 2 x 2 minors (Cauchy-Binet)
    for (Eigen::Index i = 0; i < n; ++i) {
      const double ui = scale * J(0, i), vi = scale * J(1, i);
      a += ui * ui, b += ui * vi, d += vi * vi;
      for (Eigen::Index j = i + 1; j < n; ++j) {
        // this file is compiled without contraction into fused multiply-adds (CMakeLists.txt), so
        // that proportional rows give exactly 0
        const double minor = ui * (scale * J(1, j)) - (scale * J(0, j)) * vi;
        det += minor * minor;
      }
    }
    const double largest = 0.5 * (a + d) + std::hypot(0.5 * (a - d), b);  // sigma_max^2
    return std::sqrt(det) / largest;
  }
  const Eigen::JacobiSVD<TaskJacobian> svd(J);
  const auto& s = svd.singularValues();
  return s.size() > 0 && s[0] > 0.0 ? s[s.size() - 1] / s[0] : 0.0;
}

}  // namespace bb::rikc
