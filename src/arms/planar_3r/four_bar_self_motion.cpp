#include "arms/planar_3r/four_bar_self_motion.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace bb::arms {

FourBarSelfMotion::FourBarSelfMotion(double l1, double l2, double l3, Vector2 p)
    : l1_(l1), l2_(l2), l3_(l3), p_(p) {
  constexpr double kPi = std::numbers::pi;
  const double r = p.norm();
  if (!(r > 0.0)) throw InvalidInput("planar 3R self-motion: the tip point must not be the base");
  const double theta = std::atan2(p.y(), p.x());
  // |w|^2 = r^2 + l3^2 - 2 l3 r cos(phi - theta) must lie in [(l1 - l2)^2, (l1 + l2)^2]
  const double c_outer = (r * r + l3 * l3 - (l1 + l2) * (l1 + l2)) / (2 * l3 * r);
  const double c_inner = (r * r + l3 * l3 - (l1 - l2) * (l1 - l2)) / (2 * l3 * r);
  const double lo = std::max(-1.0, c_outer), hi = std::min(1.0, c_inner);
  if (lo > hi) return;  // unreachable
  if (lo <= -1.0 && hi >= 1.0) {
    manifolds_.push_back({true, 1, 0.0, 0.0});
    manifolds_.push_back({true, -1, 0.0, 0.0});
    return;
  }
  const double a_lo = std::acos(hi), a_hi = std::acos(lo);  // feasible |phi - theta| in [a_lo, a_hi]
  if (a_lo <= 0.0) {
    manifolds_.push_back({false, 0, theta, a_hi});
  } else if (a_hi >= kPi) {
    manifolds_.push_back({false, 0, theta + kPi, kPi - a_lo});
  } else {
    manifolds_.push_back({false, 0, theta + 0.5 * (a_lo + a_hi), 0.5 * (a_hi - a_lo)});
    manifolds_.push_back({false, 0, theta - 0.5 * (a_lo + a_hi), 0.5 * (a_hi - a_lo)});
  }
}

void FourBarSelfMotion::two_r(double phi, int elbow, Eigen::Vector3d& q, Eigen::Vector3d* dq_dphi) const {
  const Vector2 u(std::cos(phi), std::sin(phi));
  const Vector2 w = p_ - l3_ * u;
  const double c2 = std::clamp((w.squaredNorm() - l1_ * l1_ - l2_ * l2_) / (2 * l1_ * l2_), -1.0, 1.0);
  q[1] = elbow * std::acos(c2);
  q[0] = std::atan2(w.y(), w.x()) - std::atan2(l2_ * std::sin(q[1]), l1_ + l2_ * std::cos(q[1]));
  q[2] = phi - q[0] - q[1];
  if (!dq_dphi) return;
  const double s1 = std::sin(q[0]), c1 = std::cos(q[0]), s12 = std::sin(q[0] + q[1]), c12 = std::cos(q[0] + q[1]);
  Eigen::Matrix2d J;
  J << -l1_ * s1 - l2_ * s12, -l2_ * s12, l1_ * c1 + l2_ * c12, l2_ * c12;
  const Eigen::Vector2d dw(l3_ * std::sin(phi), -l3_ * std::cos(phi));
  const Eigen::Vector2d d12 = J.partialPivLu().solve(dw);
  *dq_dphi << d12[0], d12[1], 1.0 - d12[0] - d12[1];
}

Eigen::Vector3d FourBarSelfMotion::configuration(int k, double s) const {
  const Manifold& m = manifolds_.at(static_cast<size_t>(k));
  Eigen::Vector3d q;
  if (m.full_circle) two_r(s, m.elbow, q, nullptr);
  else two_r(m.centre - m.half_width * std::cos(s), std::sin(s) >= 0.0 ? 1 : -1, q, nullptr);
  return q;
}

Eigen::Vector3d FourBarSelfMotion::derivative(int k, double s) const {
  const Manifold& m = manifolds_.at(static_cast<size_t>(k));
  Eigen::Vector3d q, dq;
  if (m.full_circle) {
    two_r(s, m.elbow, q, &dq);
    return dq;
  }
  two_r(m.centre - m.half_width * std::cos(s), std::sin(s) >= 0.0 ? 1 : -1, q, &dq);
  return dq * (m.half_width * std::sin(s));
}

double FourBarSelfMotion::length(int k, const Eigen::Matrix3d& W, int samples) const {
  const double h = 2.0 * std::numbers::pi / samples;
  double sum = 0.0;
  for (int i = 0; i < samples; ++i) {
    const Eigen::Vector3d d = derivative(k, (i + 0.5) * h);
    sum += std::sqrt(d.dot(W * d));
  }
  return sum * h;
}

}  // namespace bb::arms
