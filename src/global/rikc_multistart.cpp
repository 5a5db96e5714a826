#include "global/rikc_multistart.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "arms/planar_3r_vsa/rikc_self_motion_manifolds.hpp"
#include "core/error.hpp"
#include "instant/bidirectional_planner.hpp"
#include "global/joint_path.hpp"
#include "global/rikc_task_ends.hpp"
#include "instant/instantaneous_planner.hpp"

namespace bb::global {
namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

constexpr double kTwoPi = 2.0 * std::numbers::pi;

}  // namespace

MultistartResult rikc_multistart(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                                 const deform::DeformOptions& deform, const MultistartOptions& ms, const RunControl& control,
                                 const rikc::EndConditions& ends) {
  ms.validate();
  deform.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const TerminationCondition stop = control.stop.within(ms.time_budget);
  MultistartResult out;
  const arms::RikcSelfMotionManifolds manifolds(chain);
  const RikcTaskEnds at = rikc_task_ends(manifolds, task, deform.boundary, ends, "multistart");
  const bool periodic = at.periodic, fixed_start = at.fixed_start, fixed_end = at.fixed_end;
  const std::optional<arms::Elbow>& fixed_elbow = at.elbow;  // (the seeds' too)
  // the seeds' time: the task start, or the other end of a fixed one, or the middle of two
  const double t_seed = fixed_start && fixed_end ? 0.5 : (fixed_start ? 1.0 : 0.0);
  TaskVector xs;
  task.evaluate(t_seed, xs);
  manifolds.require_dexterous(Vector2(xs[0], xs[1]), t_seed);
  auto paths = manifolds.feasible_paths(xs, 4096);
  if (fixed_elbow) std::erase_if(paths, [&](const arms::RikcFeasiblePath& p) { return p.elbow != *fixed_elbow; });
  // the seeds, equally spaced in psi over every feasible path of the start (a path's psi interval
  // may wrap past pi: its upper bound is then below its lower one)
  std::vector<double> widths;
  double total = 0.0;
  for (const auto& p : paths) {
    double w = p.upper.psi - p.lower.psi;
    if (w < 0.0) w += kTwoPi;
    widths.push_back(w);
    total += w;
  }
  out.seconds_roadmap = since(t0);
  if (!(total > 0.0))
    throw InvalidInput("multistart: the task has no feasible self-motion path" + std::string(fixed_elbow ? " of the fixed configuration's elbow pose" : "") +
                       " at t = " + std::to_string(t_seed) + " (every configuration leaves the limits)");
  instant::InstantaneousOptions io;
  io.criterion = deform.criterion;
  instant::InstantaneousPlanner planner(chain, task, io);
  instant::BidirectionalOptions bo;
  bo.criterion = deform.criterion;
  instant::BidirectionalPlanner closer(chain, task, bo);
  // the class in words: the seed's elbow pose (the dexterous W-sheet has no kinematic singularity a
  // path could change it at) and the whole turns of every joint
  const auto class_text = [&](arms::Elbow elbow, const std::vector<instant::PathSample>& path) {
    std::string text = "elbow " + arms::to_string(elbow) + ", turns";
    for (int j = 0; j < chain.kinematic_joints(); ++j)
      text += " " + std::to_string(static_cast<int>(std::lround((path.back().q[j] - path.front().q[j]) / kTwoPi)));
    return text;
  };
  for (int i = 0; i < ms.seeds; ++i) {
    if (stop.should_stop()) {
      out.terminated = true;
      break;
    }
    ++out.seeds;
    if (i % 50 == 0)
      control.report({"multistart", "seeds", std::to_string(i) + " of " + std::to_string(ms.seeds) + " done", static_cast<double>(i),
                      static_cast<double>(ms.seeds), since(t0)});
    double s = total * (i + 0.5) / ms.seeds;
    size_t m = 0;
    while (m + 1 < paths.size() && s > widths[m]) s -= widths[m++];
    JointVector q0;
    if (!manifolds.configuration(xs, paths[m].elbow, paths[m].lower.psi + s, q0)) continue;  // (on an alignment)
    const auto ti = std::chrono::steady_clock::now();
    std::vector<instant::PathSample> initial;
    double initial_cost = 0.0;
    if (fixed_start || fixed_end) {
      // joined to the fixed configuration(s), the seed at the turn nearest to it
      const JointVector& ref = fixed_start ? *ends.start : *ends.end;
      const JointVector seed = lift_near(q0, ref, chain.kinematic_joints());
      const auto c = fixed_start && fixed_end ? closer.connect_via(0.0, *ends.start, 0.5, seed, 1.0, *ends.end)
                     : fixed_start            ? closer.connect(0.0, *ends.start, 1.0, seed, stop)
                                              : closer.connect(0.0, seed, 1.0, *ends.end, stop);
      out.seconds_instantaneous += since(ti);
      if (!c.met) continue;
      initial = c.samples;
      initial_cost = c.cost;
    } else if (const auto r = planner.plan(q0, stop); periodic) {
      // closed at the same configuration turned by the instantaneous path's whole turns (0 where it
      // did not reach the end)
      JointVector q1 = q0;
      if (r.completed())
        for (int j = 0; j < chain.kinematic_joints(); ++j)
          q1[j] += kTwoPi * std::round((r.samples.back().q[j] - q0[j]) / kTwoPi);
      const auto c = closer.connect(0.0, q0, 1.0, q1);
      out.seconds_instantaneous += since(ti);
      if (!c.met) continue;
      initial = c.samples;
      initial_cost = c.cost;
    } else {
      out.seconds_instantaneous += since(ti);
      if (!r.completed()) continue;
      initial = r.samples;
      initial_cost = r.cost;
    }
    ++out.completed;
    out.initial_cost_min = std::min(out.initial_cost_min, initial_cost);
    out.initial_cost_max = std::max(out.initial_cost_max, initial_cost);
    const auto td = std::chrono::steady_clock::now();
    const deform::DeformOutcome d = deform::deform_path(chain, task, initial, deform, stop);
    out.seconds_deformation += since(td);
    if (d.status == deform::DeformStatus::kTerminated) out.terminated = true;
    if (!(d.converged && d.stayed_in_class && std::isfinite(d.cost))) continue;
    ++out.deformed;
    record_seed_optimum(out, class_text(paths[m].elbow, d.path), d.cost, d.path, ms.optimum_tolerance);
  }
  std::sort(out.distinct_optima.begin(), out.distinct_optima.end(), [](const auto& a, const auto& b) { return a.cost < b.cost; });
  out.seconds_total = since(t0);
  return out;
}

}  // namespace bb::global
