#include "rikc/motion_path.hpp"

#include <cmath>
#include <numbers>

namespace bb::rikc {

LinearMotion::LinearMotion(TwistVector start, TwistVector end) : start_(std::move(start)), end_(std::move(end)) {
  if (start_.size() != end_.size() || start_.size() < 2)
    throw InvalidInput("task.motion: start and end must have the same size (2 or 3), got " +
                       std::to_string(start_.size()) + " and " + std::to_string(end_.size()));
}

void LinearMotion::evaluate(double t, TwistVector* x, TwistVector* xdot) const {
  if (x) *x = (1.0 - t) * start_ + t * end_;
  if (xdot) *xdot = end_ - start_;
}

CircleMotion::CircleMotion(Vector2 centre, double radius, double phase, double turns,
                           std::shared_ptr<const ScalarProfile> orientation)
    : centre_(centre), radius_(radius), phase_(phase), turns_(turns), orientation_(std::move(orientation)) {
  if (!(radius_ > 0.0)) throw InvalidInput("task.motion.radius: expected a positive radius, got " + std::to_string(radius_));
}

void CircleMotion::evaluate(double t, TwistVector* x, TwistVector* xdot) const {
  const double w = 2.0 * std::numbers::pi * turns_;
  const double th = phase_ + w * t;
  const int m = dim();
  if (x) {
    x->resize(m);
    (*x)[0] = centre_[0] + radius_ * std::cos(th);
    (*x)[1] = centre_[1] + radius_ * std::sin(th);
    if (orientation_) (*x)[2] = orientation_->value(t);
  }
  if (xdot) {
    xdot->resize(m);
    (*xdot)[0] = -radius_ * w * std::sin(th);
    (*xdot)[1] = radius_ * w * std::cos(th);
    if (orientation_) (*xdot)[2] = orientation_->derivative(t);
  }
}

SplineMotion::SplineMotion(CubicSpline spline) : spline_(std::move(spline)) {
  if (spline_.dim() < 2 || spline_.dim() > 3)
    throw InvalidInput("task.motion.waypoints: expected waypoints of 2 (x, y) or 3 (x, y, psi) numbers, got " +
                       std::to_string(spline_.dim()));
}

void SplineMotion::evaluate(double t, TwistVector* x, TwistVector* xdot) const {
  if (x) x->resize(dim());
  if (xdot) xdot->resize(dim());
  spline_.evaluate(t, x ? x->data() : nullptr, xdot ? xdot->data() : nullptr);
}

}  // namespace bb::rikc
