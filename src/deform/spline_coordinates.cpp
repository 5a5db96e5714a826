#include "deform/spline_coordinates.hpp"

#include <cmath>

#include "core/error.hpp"

namespace bb::deform {

const char* to_string(ComplianceSpline c) { return c == ComplianceSpline::kLog ? "log" : "linear"; }

ComplianceSpline compliance_spline_from_string(const std::string& text, const std::string& key) {
  if (text == "log") return ComplianceSpline::kLog;
  if (text == "linear") return ComplianceSpline::kLinear;
  throw InvalidInput(key + ": expected log or linear, got '" + text + "'");
}

SplineCoordinates::SplineCoordinates(const rikc::PlanarChain& chain, ComplianceSpline compliance)
    : first_log_(compliance == ComplianceSpline::kLog && chain.has_vsa() ? chain.kinematic_joints() : -1) {}

Eigen::MatrixXd SplineCoordinates::to_spline(const Eigen::MatrixXd& Q) const {
  Eigen::MatrixXd S = Q;
  if (identity()) return S;
  for (Eigen::Index r = 0; r < S.rows(); ++r)
    for (Eigen::Index c = first_log_; c < S.cols(); ++c) {
      if (!(Q(r, c) > 0.0))
        throw InvalidInput("deformation: a joint compliance must be positive for its log spline, got " +
                           std::to_string(Q(r, c)) + " in coordinate " + std::to_string(c));
      S(r, c) = std::log(Q(r, c));
    }
  return S;
}

Eigen::VectorXd SplineCoordinates::shift_to_spline(const Eigen::VectorXd& shift) const {
  for (Eigen::Index c = first_log_; !identity() && c < shift.size(); ++c)
    if (shift[c] != 0.0)
      throw InvalidInput("deformation: a periodic path's joint compliances must close (shift 0), got " +
                         std::to_string(shift[c]) + " in coordinate " + std::to_string(c));
  return shift;
}

void SplineCoordinates::to_joint(Eigen::Ref<Eigen::VectorXd> s, Eigen::Ref<Eigen::VectorXd> sd) const {
  for (Eigen::Index c = first_log_; !identity() && c < s.size(); ++c) {
    s[c] = std::exp(s[c]);
    sd[c] *= s[c];
  }
}

void SplineCoordinates::curve_to_spline(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::VectorXd> d1,
                                        Eigen::Ref<Eigen::VectorXd> d2) const {
  for (Eigen::Index c = first_log_; !identity() && c < q.size(); ++c) {
    const double r = d1[c] / q[c];
    d1[c] = r;
    d2[c] = d2[c] / q[c] - r * r;
  }
}

void SplineCoordinates::gradient_to_spline(const Eigen::Ref<const Eigen::VectorXd>& q,
                                           const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> dL_dq,
                                           Eigen::Ref<Eigen::VectorXd> dL_dqd) const {
  for (Eigen::Index c = first_log_; !identity() && c < q.size(); ++c) {
    dL_dq[c] = dL_dq[c] * q[c] + dL_dqd[c] * qd[c];
    dL_dqd[c] *= q[c];
  }
}

bool SplineCoordinates::separable_weight(const rikc::PlanarChain& chain, rikc::Criterion criterion, int c, double s,
                                         double& w, double& dw, double& ddw) const {
  if (!is_log(c)) return rikc::separable_weight(chain, criterion, c, s, w, dw, ddw);
  const double q = std::exp(s);
  double wq, dwq, ddwq;
  if (!rikc::separable_weight(chain, criterion, c, q, wq, dwq, ddwq)) return false;
  const double q2 = q * q;
  w = wq * q2;
  dw = (dwq * q + 2.0 * wq) * q2;
  ddw = (ddwq * q2 + 5.0 * dwq * q + 4.0 * wq) * q2;
  return true;
}

}  // namespace bb::deform
