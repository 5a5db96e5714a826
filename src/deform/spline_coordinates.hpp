#pragma once
// The coordinates the deformation's joint path spline interpolates. Sec. 3.6 interpolates the joint
// coordinates q themselves; for an arm with VSAs the joint compliances may instead be interpolated
// in s = log q_c (ComplianceSpline::kLog). Then the spline never leaves the actuator map's domain
// q_c > 0 between its nodes (a cubic in q_c overshoots past 0 where the feasible set pinches at a
// C_f apex of Ch. 4 and a compliance is near its lower limit), and under the actuator criterion
// (4.20), w = (xi q_c)^-2, a compliance's cost rate is 1/2 (ds/dt)^2 / xi^2: flat in s, so the
// spline is the natural interpolant of the cost. Positions keep s = q.
#include <Eigen/Core>
#include <string>

#include "rikc/actuator_map.hpp"
#include "rikc/planar_chain.hpp"

namespace bb::deform {

enum class ComplianceSpline {
  kLinear,  ///< the spline in q_c (Sec. 3.6)
  kLog,     ///< the spline in log q_c
};
[[nodiscard]] const char* to_string(ComplianceSpline c);
/// "linear" or "log"; throws bb::InvalidInput naming `key` otherwise.
[[nodiscard]] ComplianceSpline compliance_spline_from_string(const std::string& text, const std::string& key);

class SplineCoordinates {
 public:
  /// s = q on every coordinate.
  SplineCoordinates() = default;
  /// kLog on an arm without VSAs is the identity too.
  SplineCoordinates(const rikc::PlanarChain& chain, ComplianceSpline compliance);

  /// The first coordinate interpolated in log q (the joint compliances), -1 when none is.
  [[nodiscard]] int first_log() const { return first_log_; }
  [[nodiscard]] bool identity() const { return first_log_ < 0; }
  [[nodiscard]] bool is_log(int c) const { return first_log_ >= 0 && c >= first_log_; }

  /// Configurations (one per row) to spline coordinates; throws bb::InvalidInput where a log
  /// coordinate is not positive.
  [[nodiscard]] Eigen::MatrixXd to_spline(const Eigen::MatrixXd& Q) const;
  /// A periodic shift q_k - q_1 in spline coordinates: log coordinates (compliances) do not wind, so
  /// their shift must be 0 (throws bb::InvalidInput otherwise); positions keep theirs.
  [[nodiscard]] Eigen::VectorXd shift_to_spline(const Eigen::VectorXd& shift) const;
  /// (s, ds/dt) to (q, dq/dt) in place: q = e^s, dq/dt = q ds/dt on log coordinates.
  void to_joint(Eigen::Ref<Eigen::VectorXd> s, Eigen::Ref<Eigen::VectorXd> sd) const;
  /// The derivatives of a curve q(psi) (d1 = dq/dpsi, d2 = d^2q/dpsi^2 at q) in spline coordinates,
  /// in place: ds/dpsi = d1 / q, d^2s/dpsi^2 = d2 / q - (d1 / q)^2 on log coordinates.
  void curve_to_spline(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::VectorXd> d1,
                       Eigen::Ref<Eigen::VectorXd> d2) const;
  /// A cost rate's gradient at (q, dq/dt) to spline coordinates, in place: dL/ds = dL/dq q +
  /// dL/dqdot qdot and dL/dsdot = dL/dqdot q on log coordinates (chain rule of q = e^s).
  void gradient_to_spline(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                          Eigen::Ref<Eigen::VectorXd> dL_dq, Eigen::Ref<Eigen::VectorXd> dL_dqd) const;
  /// rikc::separable_weight in spline coordinates: the cost rate 1/2 w(q) qdot^2 of coordinate c is
  /// 1/2 omega(s) sdot^2 with omega = w q^2, omega' = (w' q + 2 w) q^2, omega'' = w'' q^4 + 5 w' q^3
  /// + 4 w q^2 on a log coordinate (q = e^s). False where W is not separable.
  bool separable_weight(const rikc::PlanarChain& chain, rikc::Criterion criterion, int c, double s, double& w,
                        double& dw, double& ddw) const;

 private:
  int first_log_ = -1;
};

}  // namespace bb::deform
