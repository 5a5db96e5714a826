#include "rikc/scalar_profile.hpp"

#include <cmath>

#include "rikc/types.hpp"

namespace bb::rikc {

ScalarProfile ScalarProfile::constant(double value) {
  ScalarProfile p;
  p.kind_ = Kind::kConstant;
  p.a_ = value;
  return p;
}

ScalarProfile ScalarProfile::linear(double a, double b) {
  ScalarProfile p;
  p.kind_ = Kind::kLinear;
  p.a_ = a;
  p.b_ = b;
  return p;
}

ScalarProfile ScalarProfile::power(double offset, double scale, double base) {
  if (!(base > 0.0)) throw InvalidInput("power profile: base must be positive, got " + std::to_string(base));
  ScalarProfile p;
  p.kind_ = Kind::kPower;
  p.a_ = offset;
  p.b_ = scale;
  p.c_ = base;
  return p;
}

ScalarProfile ScalarProfile::spline(const std::vector<double>& values, SplineEnd end) {
  ScalarProfile p;
  p.kind_ = Kind::kSpline;
  Eigen::MatrixXd v(static_cast<Eigen::Index>(values.size()), 1);
  for (size_t i = 0; i < values.size(); ++i) v(static_cast<Eigen::Index>(i), 0) = values[i];
  p.spline_ = std::make_shared<const CubicSpline>(std::move(v), end);
  return p;
}

double ScalarProfile::value(double t) const {
  switch (kind_) {
    case Kind::kConstant: return a_;
    case Kind::kLinear: return a_ + (b_ - a_) * t;
    case Kind::kPower: return a_ + b_ * std::pow(c_, t);
    case Kind::kSpline: {
      double v;
      spline_->evaluate(t, &v, nullptr);
      return v;
    }
  }
  return 0.0;
}

double ScalarProfile::derivative(double t) const {
  switch (kind_) {
    case Kind::kConstant: return 0.0;
    case Kind::kLinear: return b_ - a_;
    case Kind::kPower: return b_ * std::log(c_) * std::pow(c_, t);
    case Kind::kSpline: {
      double d;
      spline_->evaluate(t, nullptr, &d);
      return d;
    }
  }
  return 0.0;
}

}  // namespace bb::rikc
