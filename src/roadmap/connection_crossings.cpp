#include "roadmap/connection_crossings.hpp"

#include <cmath>
#include <numbers>

namespace bb::roadmap {

std::vector<ConnectionCrossing> connection_crossings(const BifurcationModel& model, int sheet,
                                                     const rikc::TaskManipulationPath& task,
                                                     selfmotion::SelfMotionTracer& tracer,
                                                     const std::vector<instant::PathSample>& samples, double t0,
                                                     double t1) {
  std::vector<ConnectionCrossing> out;
  if (model.connection_paths(sheet) == 0) return out;
  TaskVector x;
  JointVector gradient, dq;
  bool have_previous = false;
  double g_previous = 0.0;
  for (size_t i = 0; i < samples.size(); ++i) {
    const auto& s = samples[i];
    if (s.t < t0 || s.t > t1) {
      have_previous = false;
      continue;
    }
    task.evaluate(s.t, x);
    const double g = model.connection_function(sheet, x, s.q, &gradient);
    if (have_previous && std::abs(g - g_previous) < 0.5 * std::numbers::pi && ((g > 0) != (g_previous > 0))) {
      // interpolate the crossing; classify it at the nearer sample
      const double a = g_previous / (g_previous - g);
      const auto& near = a < 0.5 ? samples[i - 1] : s;
      TaskVector xn;
      task.evaluate(near.t, xn);
      (void)model.connection_function(sheet, xn, near.q, &gradient);
      double orientation = 1.0;
      if (tracer.tangent(near.q, nullptr, dq)) orientation = gradient.dot(dq) >= 0 ? 1.0 : -1.0;
      const int sign = (g > g_previous ? 1 : -1) * static_cast<int>(orientation);
      out.push_back({samples[i - 1].t + a * (s.t - samples[i - 1].t), model.connection_path_of(sheet, xn, near.q), sign});
    }
    g_previous = g;
    have_previous = true;
  }
  return out;
}

std::array<int, 2> net_crossings(const std::vector<ConnectionCrossing>& crossings) {
  std::array<int, 2> h{};
  for (const auto& c : crossings) h[static_cast<size_t>(c.path)] += c.sign;
  return h;
}

}  // namespace bb::roadmap
