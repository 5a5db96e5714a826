#pragma once
// The compliance part C_x(t) of a task manipulation path with its analytic derivative: matrix
// interpolation between two compliances, or eigen-form (lambda_1, lambda_2, axis angle) as in the
// block-sliding (2.38)-(2.40) and crank (4.17)-(4.18) tasks.
#include <optional>

#include "rikc/scalar_profile.hpp"
#include "rikc/types.hpp"

namespace bb::rikc {

class CompliancePath {
 public:
  virtual ~CompliancePath() = default;
  [[nodiscard]] virtual int dim() const = 0;  ///< m_p
  virtual void evaluate(double t, ComplianceMatrix* c, ComplianceMatrix* cdot) const = 0;
};

/// C(t) = (1 - t) C_start + t C_end  (2.47).
class LinearCompliance final : public CompliancePath {
 public:
  LinearCompliance(ComplianceMatrix start, ComplianceMatrix end);
  [[nodiscard]] int dim() const override { return static_cast<int>(start_.rows()); }
  void evaluate(double t, ComplianceMatrix* c, ComplianceMatrix* cdot) const override;

 private:
  ComplianceMatrix start_, end_;
};

/// Translational block R(a) diag(lambda_1, lambda_2) R(a)^T, the lambda_1 axis u_1 = (cos a, sin a);
/// lambda_1 = lambda_2 / gamma when an aspect ratio gamma is given. For general planar tasks a
/// rotational compliance C_33(t) is added, uncoupled from translation.
class EigenCompliance final : public CompliancePath {
 public:
  struct Profiles {
    std::optional<ScalarProfile> lambda1;       ///< exactly one of lambda1 and aspect_ratio
    std::optional<ScalarProfile> aspect_ratio;  ///< gamma = lambda_2 / lambda_1
    ScalarProfile lambda2 = ScalarProfile::constant(0.1);
    ScalarProfile angle = ScalarProfile::constant(0.0);
    std::optional<ScalarProfile> rotational;    ///< C_33, general planar tasks only
  };
  explicit EigenCompliance(Profiles profiles);
  [[nodiscard]] int dim() const override { return profiles_.rotational ? 3 : 2; }
  void evaluate(double t, ComplianceMatrix* c, ComplianceMatrix* cdot) const override;

 private:
  Profiles profiles_;
};

}  // namespace bb::rikc
