#pragma once
// The analytic self-motion manifolds of a planar 3R chain holding its tip at a point p (a particle
// task without compliance; Sec. 2.5.3, 3.7.1, 4.2.2): the chain is a four-bar with ground link |p|,
// parametrised by the tip orientation phi = q1 + q2 + q3 and the elbow sign. Where the wrist point
// w = p - l3 (cos phi, sin phi) reaches the whole circle of orientations, each elbow sign is its own
// closed manifold (W-sheets 1 and 3 of Fig. 3.10); where phi is confined to an arc, the two elbows
// join at the arc's ends into one closed manifold (W-sheets 2 and 4). Used to cross-check the
// numeric tracer.
#include <Eigen/Core>
#include <vector>

#include "rikc/types.hpp"

namespace bb::arms {

class FourBarSelfMotion {
 public:
  FourBarSelfMotion(double l1, double l2, double l3, Vector2 p);

  struct Manifold {
    bool full_circle = false;  ///< phi covers the circle (one elbow sign) or an arc (both joined)
    int elbow = 1;             ///< the elbow sign of a full-circle manifold
    double centre = 0.0;       ///< an arc's centre and half-width in phi
    double half_width = 0.0;
  };
  [[nodiscard]] const std::vector<Manifold>& manifolds() const { return manifolds_; }

  /// The configuration (q1, q2, q3) of manifold k at the periodic parameter s in [0, 2 pi): phi = s
  /// on a full circle; phi = centre - half_width cos s with elbow sign(sin s) on an arc.
  [[nodiscard]] Eigen::Vector3d configuration(int k, double s) const;
  /// dq/ds.
  [[nodiscard]] Eigen::Vector3d derivative(int k, double s) const;
  /// The manifold's length in the metric W: the integral of sqrt(q'^T W q') over one period
  /// (midpoint rule: spectrally accurate for the smooth periodic integrand).
  [[nodiscard]] double length(int k, const Eigen::Matrix3d& W, int samples = 1 << 14) const;

 private:
  void two_r(double phi, int elbow, Eigen::Vector3d& q, Eigen::Vector3d* dq_dphi) const;
  double l1_, l2_, l3_;
  Vector2 p_;
  std::vector<Manifold> manifolds_;
};

}  // namespace bb::arms
