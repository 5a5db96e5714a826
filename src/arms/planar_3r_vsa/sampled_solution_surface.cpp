#include "arms/planar_3r_vsa/sampled_solution_surface.hpp"

#include <numbers>
#include <string>

namespace bb::arms {

SampledSolutionSurface sample_solution_surface(const RikcSelfMotionManifolds& manifolds,
                                               const rikc::TaskManipulationPath& task,
                                               const SurfaceSamplingOptions& options) {
  if (options.times < 2) throw InvalidInput("solution surface: times must be at least 2, got " + std::to_string(options.times));
  if (options.psi_samples < 8)
    throw InvalidInput("solution surface: psi samples must be at least 8, got " + std::to_string(options.psi_samples));
  if (static_cast<double>(options.times) * options.psi_samples * 2 > 2e7)
    throw InvalidInput("solution surface: times x psi samples x 2 elbows must be at most 2e7");
  SampledSolutionSurface s;
  const int n = options.psi_samples;
  s.times.resize(static_cast<size_t>(options.times));
  s.psi.resize(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) s.psi[static_cast<size_t>(j)] = -std::numbers::pi + (j + 0.5) * kTwoPi / n;
  const size_t total = static_cast<size_t>(options.times) * 2 * static_cast<size_t>(n);
  s.manifold.assign(total, 0);
  s.feasible.assign(total, 0);
  s.compliances.assign(total, Eigen::Vector3d::Zero());
  for (int k = 0; k < options.times; ++k) {
    const double t = static_cast<double>(k) / (options.times - 1);
    s.times[static_cast<size_t>(k)] = t;
    TaskVector x;
    task.evaluate(t, x);
    const Vector2 p(x[0], x[1]);
    manifolds.require_dexterous(p, t);
    for (const Elbow elbow : {Elbow::kUp, Elbow::kDown}) {
      const auto ms = manifolds.manifolds(p, elbow);
      for (int j = 0; j < n; ++j) {
        const size_t i = s.index(k, elbow, j);
        const double psi = s.psi[static_cast<size_t>(j)];
        JointVector q;
        if (!manifolds.configuration(x, elbow, psi, q)) continue;
        s.manifold[i] = manifold_containing(ms, psi);
        s.feasible[i] = manifolds.within_limits(q) ? 1 : 0;
        s.compliances[i] = q.tail<3>();
      }
    }
  }
  return s;
}

}  // namespace bb::arms
