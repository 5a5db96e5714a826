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
        const double d = ms[0].psi_lower + wrap_to_period(psi - ms[0].psi_lower, kTwoPi);
        int id = ms[3].id;
        for (const auto& m : ms)
          if (d < m.psi_upper) {
            id = m.id;
            break;
          }
        JointVector q;
        if (!manifolds.configuration(x, elbow, psi, q)) continue;
        s.manifold[i] = id;
        s.feasible[i] = manifolds.within_limits(q) ? 1 : 0;
        s.compliances[i] = q.tail<3>();
      }
      // runs of feasible samples on one manifold, cyclic in psi
      const auto same_run = [&](int a, int b) {
        const size_t ia = s.index(k, elbow, a), ib = s.index(k, elbow, b);
        return s.feasible[ia] && s.feasible[ib] && s.manifold[ia] == s.manifold[ib];
      };
      int start = 0;  // a sample that starts a run (or any sample, when the slice is one run)
      while (start < n && same_run((start + n - 1) % n, start)) ++start;
      if (start == n) {
        if (s.feasible[s.index(k, elbow, 0)]) s.intervals.push_back({k, elbow, s.manifold[s.index(k, elbow, 0)], 0, n});
        continue;
      }
      for (int c = 0; c < n;) {
        const int j = (start + c) % n;
        if (!s.feasible[s.index(k, elbow, j)]) {
          ++c;
          continue;
        }
        int len = 1;
        while (c + len < n && same_run((j + len - 1) % n, (j + len) % n)) ++len;
        s.intervals.push_back({k, elbow, s.manifold[s.index(k, elbow, j)], j, len});
        c += len;
      }
    }
  }
  return s;
}

}  // namespace bb::arms
