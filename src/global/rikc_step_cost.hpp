#pragma once
// The cost (3.2) of one step of a 3R-VSA grid path between configurations qa and qb dt apart, the
// edge weight of both Ch. 4 dynamic programs (the route seed and the roadmap-free baseline): the
// kinematic angles linear in t by their nearest turn, the joint compliances log-linear (so that the
// step stays inside q_c > 0), W at the middle configuration.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "rikc/actuator_map.hpp"
#include "instant/instantaneous_planner.hpp"
#include "rikc/planar_chain.hpp"

namespace bb::global {

/// The middle configuration, the velocity and W of a step (reused between calls: no allocation).
struct RikcStepScratch {
  JointVector middle, velocity;
  JointMatrix W;
};

/// (3.2) on the step, 1/2 qdot^T W(q_mid) qdot dt; qa, qb with all compliances positive.
[[nodiscard]] inline double rikc_step_cost(const rikc::PlanarChain& chain, rikc::Criterion criterion, const JointVector& qa,
                                           const JointVector& qb, double dt, RikcStepScratch& s) {
  const int np = chain.kinematic_joints(), n = chain.joint_coordinates();
  s.middle.resize(n);
  s.velocity.resize(n);
  for (int i = 0; i < n; ++i) {
    if (i < np) {
      const double d = std::remainder(qb[i] - qa[i], 2.0 * std::numbers::pi);
      s.middle[i] = qa[i] + 0.5 * d;
      s.velocity[i] = d / dt;
    } else {
      s.middle[i] = std::sqrt(qa[i] * qb[i]);
      s.velocity[i] = s.middle[i] * std::log(qb[i] / qa[i]) / dt;
    }
  }
  rikc::weighting_matrix(chain, criterion, s.middle, s.W);
  return 0.5 * s.velocity.dot(s.W * s.velocity) * dt;
}

/// (3.2) of a sampled path over [a, b] (the sum of its steps' costs, linear between samples; a
/// step partly inside counts its share): the cost of a deformed path's piece (Step 5's bound repair).
[[nodiscard]] inline double rikc_path_cost(const rikc::PlanarChain& chain, rikc::Criterion criterion,
                                           const std::vector<instant::PathSample>& path, double a, double b) {
  RikcStepScratch scratch;
  double cost = 0.0;
  for (size_t k = 0; k + 1 < path.size(); ++k) {
    const double ta = path[k].t, tb = path[k + 1].t, overlap = std::min(tb, b) - std::max(ta, a);
    if (!(tb > ta) || !(overlap > 0.0)) continue;
    cost += rikc_step_cost(chain, criterion, path[k].q, path[k + 1].q, tb - ta, scratch) * overlap / (tb - ta);
  }
  return cost;
}

}  // namespace bb::global
