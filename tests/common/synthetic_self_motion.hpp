#pragma once
// Synthetic self-motion paths for the deformation tests: smooth curves through random
// configurations (the deformation's algebra does not need them to realise a task).
#include <random>
#include <vector>

#include "deform/reduced_deformation.hpp"
#include "rikc/planar_chain.hpp"
#include "selfmotion/self_motion_path.hpp"

namespace bb::deform {

// q(psi) = q0 + a psi + b psi^2 on [-1, 1], sampled every 0.05 (compliances stay in [0.3, 1.1])
inline selfmotion::SelfMotionPath synthetic_path(const rikc::PlanarChain& chain, std::mt19937& rng) {
  const int n = chain.joint_coordinates(), np = chain.kinematic_joints();
  std::uniform_real_distribution<double> angle(-2.0, 2.0), slope(-0.6, 0.6), comp(0.6, 0.8), small(-0.1, 0.1);
  JointVector q0(n), a(n), b(n);
  for (int c = 0; c < n; ++c) {
    q0[c] = c < np ? angle(rng) : comp(rng);
    a[c] = c < np ? slope(rng) : small(rng);
    b[c] = c < np ? 0.5 * slope(rng) : small(rng);
  }
  std::vector<double> psi;
  std::vector<JointVector> q, dq;
  for (int j = 0; j <= 40; ++j) {
    const double s = -1.0 + 0.05 * j;
    psi.push_back(s);
    q.push_back(q0 + s * a + s * s * b);
    dq.push_back(a + 2 * s * b);
  }
  return selfmotion::SelfMotionPath(psi, q, dq, {}, {}, np);
}

// A free-end reduced deformation (3.13) of k nodes evenly spaced in [0, 1], each on a synthetic path
inline ReducedDeformation synthetic_free_deformation(const rikc::PlanarChain& chain, std::mt19937& rng, int k) {
  std::vector<double> t;
  std::vector<selfmotion::SelfMotionPath> paths;
  for (int i = 0; i < k; ++i) {
    t.push_back(static_cast<double>(i) / (k - 1));
    paths.push_back(synthetic_path(chain, rng));
  }
  return ReducedDeformation(chain, rikc::Criterion::kActuatorVelocity, t, std::move(paths), PathBoundary::kFree);
}

}  // namespace bb::deform
