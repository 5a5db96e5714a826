#pragma once
// A scalar function of normalised time with its derivative, for eigen-form compliance paths
// (lambda_1(t), lambda_2(t), aspect ratio gamma(t), axis angle(t)) and task orientations.
#include <memory>
#include <vector>

#include "rikc/cubic_spline.hpp"

namespace bb::rikc {

class ScalarProfile {
 public:
  static ScalarProfile constant(double value);
  /// a + (b - a) t
  static ScalarProfile linear(double a, double b);
  /// offset + scale * base^t, e.g. the block-sliding aspect ratio gamma = 11 - 10^t (2.40).
  static ScalarProfile power(double offset, double scale, double base);
  /// Cubic spline through values at uniform t.
  static ScalarProfile spline(const std::vector<double>& values, SplineEnd end = SplineEnd::kNotAKnot);

  [[nodiscard]] double value(double t) const;
  [[nodiscard]] double derivative(double t) const;

 private:
  enum class Kind { kConstant, kLinear, kPower, kSpline };
  Kind kind_ = Kind::kConstant;
  double a_ = 0, b_ = 0, c_ = 0;
  std::shared_ptr<const CubicSpline> spline_;
};

}  // namespace bb::rikc
