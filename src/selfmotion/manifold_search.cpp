#include "selfmotion/manifold_search.hpp"

#include <cmath>
#include <limits>
#include <random>

#include "instant/start_projection.hpp"

namespace bb::selfmotion {

std::vector<SelfMotionPath> find_self_motion_paths(SelfMotionTracer& tracer, const TaskVector& x,
                                                   const ManifoldSearchOptions& options, const TerminationCondition& stop) {
  const auto& chain = tracer.chain();
  const int n = chain.joint_coordinates(), np = chain.kinematic_joints();
  std::mt19937 rng(options.random_seed);
  std::uniform_real_distribution<double> angle(-3.14159265358979, 3.14159265358979), unit(0.0, 1.0);
  std::vector<SelfMotionPath> found;
  instant::ProjectionOptions projection;
  projection.tolerance = std::numeric_limits<double>::infinity();
  for (int k = 0; k < options.seeds && !stop.should_stop(); ++k) {
    JointVector q(n);
    for (int i = 0; i < n; ++i) {
      const double lo = chain.lower_limit(i), hi = chain.upper_limit(i);
      if (i >= np) {  // compliances log-uniform within the VSA's limits
        q[i] = lo * std::pow(hi / lo, unit(rng));
      } else {
        q[i] = std::isfinite(lo) && std::isfinite(hi) ? lo + (hi - lo) * unit(rng) : angle(rng);
      }
    }
    const auto projected = instant::project_onto_task_point(chain, tracer.space(), x, q, projection);
    if (!projected.ok()) continue;  // this seed did not converge, or left the limits
    const JointVector& on_task = projected.q;
    bool known = false;
    for (const auto& path : found)
      if (path.project(on_task).distance < options.duplicate_tolerance) known = true;
    if (known) continue;
    auto traced = tracer.try_trace(x, on_task, nullptr, stop);
    if (traced.path) found.push_back(std::move(*traced.path));  // else a singular seed
  }
  return found;
}

}  // namespace bb::selfmotion
