#pragma once
// The kinematic part x_p(t) of a task manipulation path with its analytic derivative:
// straight line (2.47), circle (the crank, 4.16) and cubic spline through waypoints.
#include <memory>

#include "rikc/cubic_spline.hpp"
#include "rikc/scalar_profile.hpp"
#include "rikc/types.hpp"

namespace bb::rikc {

class MotionPath {
 public:
  virtual ~MotionPath() = default;
  /// m_p: 2 (position) or 3 (position and orientation psi).
  [[nodiscard]] virtual int dim() const = 0;
  /// x_p(t) and dx_p/dt (each pointer may be null).
  virtual void evaluate(double t, TwistVector* x, TwistVector* xdot) const = 0;
};

/// x_p(t) = (1 - t) start + t end  (2.47), (2.37).
class LinearMotion final : public MotionPath {
 public:
  LinearMotion(TwistVector start, TwistVector end);
  [[nodiscard]] int dim() const override { return static_cast<int>(start_.size()); }
  void evaluate(double t, TwistVector* x, TwistVector* xdot) const override;

 private:
  TwistVector start_, end_;
};

/// p(t) = centre + radius (cos theta, sin theta), theta = phase + 2 pi turns t  (4.16); with an
/// orientation profile, a general planar motion.
class CircleMotion final : public MotionPath {
 public:
  CircleMotion(Vector2 centre, double radius, double phase, double turns,
               std::shared_ptr<const ScalarProfile> orientation = nullptr);
  [[nodiscard]] int dim() const override { return orientation_ ? 3 : 2; }
  void evaluate(double t, TwistVector* x, TwistVector* xdot) const override;

 private:
  Vector2 centre_;
  double radius_, phase_, turns_;
  std::shared_ptr<const ScalarProfile> orientation_;
};

/// Cubic spline through waypoints at uniform t (rows: waypoints; columns: x, y[, psi]).
class SplineMotion final : public MotionPath {
 public:
  explicit SplineMotion(CubicSpline spline);
  [[nodiscard]] int dim() const override { return spline_.dim(); }
  void evaluate(double t, TwistVector* x, TwistVector* xdot) const override;

 private:
  CubicSpline spline_;
};

}  // namespace bb::rikc
