#include "rikc/compliance_path.hpp"

#include <cmath>

namespace bb::rikc {

LinearCompliance::LinearCompliance(ComplianceMatrix start, ComplianceMatrix end)
    : start_(std::move(start)), end_(std::move(end)) {
  if (start_.rows() != end_.rows() || start_.rows() != start_.cols() || end_.rows() != end_.cols())
    throw InvalidInput("task.compliance: start and end must be square matrices of the same size");
}

void LinearCompliance::evaluate(double t, ComplianceMatrix* c, ComplianceMatrix* cdot) const {
  if (c) *c = (1.0 - t) * start_ + t * end_;
  if (cdot) *cdot = end_ - start_;
}

EigenCompliance::EigenCompliance(Profiles profiles) : profiles_(std::move(profiles)) {
  if (profiles_.lambda1.has_value() == profiles_.aspect_ratio.has_value())
    throw InvalidInput("task.compliance: give exactly one of lambda1 and aspect_ratio");
}

void EigenCompliance::evaluate(double t, ComplianceMatrix* c, ComplianceMatrix* cdot) const {
  const double l2 = profiles_.lambda2.value(t), dl2 = profiles_.lambda2.derivative(t);
  double l1, dl1;
  if (profiles_.lambda1) {
    l1 = profiles_.lambda1->value(t);
    dl1 = profiles_.lambda1->derivative(t);
  } else {
    const double g = profiles_.aspect_ratio->value(t), dg = profiles_.aspect_ratio->derivative(t);
    l1 = l2 / g;
    dl1 = dl2 / g - l2 * dg / (g * g);
  }
  const double a = profiles_.angle.value(t), da = profiles_.angle.derivative(t);
  const double ca = std::cos(a), sa = std::sin(a);
  // C = l1 u1 u1^T + l2 u2 u2^T, u1 = (c, s), u2 = (-s, c)
  const double c11 = l1 * ca * ca + l2 * sa * sa;
  const double c12 = (l1 - l2) * ca * sa;
  const double c22 = l1 * sa * sa + l2 * ca * ca;
  const int m = dim();
  if (c) {
    c->setZero(m, m);
    (*c)(0, 0) = c11;
    (*c)(0, 1) = (*c)(1, 0) = c12;
    (*c)(1, 1) = c22;
    if (m == 3) (*c)(2, 2) = profiles_.rotational->value(t);
  }
  if (cdot) {
    const double s2 = 2.0 * sa * ca, c2 = ca * ca - sa * sa;
    cdot->setZero(m, m);
    (*cdot)(0, 0) = dl1 * ca * ca + dl2 * sa * sa + (l2 - l1) * s2 * da;
    (*cdot)(0, 1) = (*cdot)(1, 0) = 0.5 * (dl1 - dl2) * s2 + (l1 - l2) * c2 * da;
    (*cdot)(1, 1) = dl1 * sa * sa + dl2 * ca * ca + (l1 - l2) * s2 * da;
    if (m == 3) (*cdot)(2, 2) = profiles_.rotational->derivative(t);
  }
}

}  // namespace bb::rikc
