#include "global/boundary_task.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "instant/start_projection.hpp"

namespace bb::global {

BoundaryTask boundary_task(const rikc::Problem& problem, const roadmap::BifurcationModel& model,
                           const SolveOptions& options) {
  const rikc::TaskManipulationPath& task = problem.task();
  BoundaryTask out{task, options.roadmap, 0.0};
  out.roadmap.criterion = problem.criterion();
  const auto boundary = problem.boundary();
  if (boundary == deform::PathBoundary::kPeriodic) {
    constexpr double kCycle = 1e-6;  // of x and dx/dt: a closed spline or circle meets it to rounding
    if (const double gap = task.cycle_gap(); gap > kCycle)
      throw InvalidInput("deform.boundary: periodic ends need a cyclic task (x and dx/dt equal at t = 0 and 1), but they differ by " +
                         std::to_string(gap));
    const auto cv = model.coregular_values(task);
    if (cv.empty())
      throw InvalidInput("deform.boundary: periodic ends need a task that crosses a coregular value (the roadmap starts on one)");
    out.shift = cv.front().t;
    out.task = task.shifted(out.shift);
    out.roadmap.closed_on_condition = cv.front().condition;
    return out;
  }
  out.roadmap.fixed_start = problem.ends().start;  // the problem holds them exactly where the boundary does
  out.roadmap.fixed_end = problem.ends().end;
  return out;
}

Samples unshift(const Samples& path, double shift, const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task) {
  if (shift == 0.0 || path.size() < 2) return path;
  const int angles = chain.kinematic_joints();
  JointVector turns = JointVector::Zero(path.front().q.size());  // q(1) - q(0): whole turns of the angles
  for (int i = 0; i < angles; ++i)
    turns[i] = 2 * std::numbers::pi * std::round((path.back().q[i] - path.front().q[i]) / (2 * std::numbers::pi));
  // the seam tau = 1 - shift (t = 0 and 1) as a sample, projected onto the task
  const double seam = 1.0 - shift;
  TaskVector x;
  task.evaluate(0.0, x);
  instant::ProjectionOptions po;
  po.tolerance = 1e-3;
  const JointVector q_near = interpolate(path, seam);
  const auto projected = instant::project_onto_task_point(chain, task.space(), x, q_near, po);
  const JointVector q_seam = projected.ok() ? projected.q : q_near;  // a cycle's samples lie on the task: the interpolation is off it by its error only
  auto moved = [](instant::PathSample smp, double t, const JointVector& q) {
    smp.t = t;
    smp.q = q;
    return smp;
  };
  auto nearest = [&](double tau) {
    return *std::min_element(path.begin(), path.end(),
                             [&](const auto& a, const auto& b) { return std::abs(a.t - tau) < std::abs(b.t - tau); });
  };
  Samples out{moved(nearest(seam), 0.0, q_seam - turns)};
  for (const auto& smp : path)
    if (smp.t > seam + 1e-12) out.push_back(moved(smp, smp.t - seam, smp.q - turns));
  for (const auto& smp : path)
    if (smp.t < seam - 1e-12 && smp.t + shift > out.back().t + 1e-12) out.push_back(moved(smp, smp.t + shift, smp.q));
  out.push_back(moved(nearest(seam), 1.0, q_seam));
  return out;
}

}  // namespace bb::global
