#pragma once
// Exponential compliance-versus-actuation profile of a variable stiffness actuator (2.26)-(2.27).
#include <cmath>

namespace bb::rikc {

struct VsaProfile {
  double c0 = 0.001;              ///< compliance at actuator position 0
  double xi = 5.86;               ///< exponential rate (thesis, Sec. 2.5.2)
  double compliance_min = 0.001;  ///< lower compliance limit c_min > 0
  double compliance_max = 10.0;   ///< upper compliance limit c_max

  /// q_c = c0 exp(xi phi_c)  (2.26)
  [[nodiscard]] double compliance(double phi_c) const { return c0 * std::exp(xi * phi_c); }
  /// phi_c = ln(q_c / c0) / xi  (2.27)
  [[nodiscard]] double actuator(double q_c) const { return std::log(q_c / c0) / xi; }
  /// d phi_c / d q_c = 1 / (xi q_c): the VSA sensitivity of (4.20)
  [[nodiscard]] double actuator_derivative(double q_c) const { return 1.0 / (xi * q_c); }
  /// Throws bb::InvalidInput unless 0 < c0, 0 < xi, 0 < compliance_min < compliance_max.
  void validate() const;
};

}  // namespace bb::rikc
