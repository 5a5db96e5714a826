#pragma once
// Random configurations of the planar arms for the self-motion tests (the recentring and the atlas
// tests): a configuration inside the limits and its task point, and the task error of a
// configuration at a task point.
#include <algorithm>
#include <numbers>
#include <random>
#include <utility>

#include "rikc/forward_map.hpp"
#include "rikc/planar_chain.hpp"

namespace bb::testing {

struct Arm {
  rikc::PlanarChain chain;
  rikc::TaskSpace space;
};

/// A random configuration inside the limits (angles in (-pi, pi), compliances in their range, 5%
/// off either end) and its task point.
inline std::pair<JointVector, TaskVector> random_start(const Arm& arm, std::mt19937& rng) {
  constexpr double kPi = std::numbers::pi;
  const int n = arm.chain.joint_coordinates();
  JointVector q(n);
  for (int i = 0; i < n; ++i) {
    const double lo = std::max(arm.chain.lower_limit(i), -0.95 * kPi), hi = std::min(arm.chain.upper_limit(i), 0.95 * kPi);
    q[i] = std::uniform_real_distribution<double>(lo + 0.05 * (hi - lo), hi - 0.05 * (hi - lo))(rng);
  }
  TaskVector x;
  rikc::forward_map(arm.chain, arm.space, q, x);
  return std::pair{q, x};
}

/// max |f(q) - x|
inline double task_error(const Arm& arm, const JointVector& q, const TaskVector& x) {
  TaskVector f;
  rikc::forward_map(arm.chain, arm.space, q, f);
  return (f - x).cwiseAbs().maxCoeff();
}

}  // namespace bb::testing
