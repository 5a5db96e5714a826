#include "feasible/boundary_edge_planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace bb::feasible {

using instant::InstantaneousOptions;
using instant::InstantaneousPlanner;
using instant::InstantaneousResult;
using instant::PathSample;
using instant::LimitEvent;

namespace {
std::string format(const char* fmt, double a) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}
}  // namespace

const char* to_string(BoundaryEdgeEnd end) {
  switch (end) {
    case BoundaryEdgeEnd::kTaskEnd: return "task_end";
    case BoundaryEdgeEnd::kPrematureTwoSaturated: return "premature_two_saturated";
    case BoundaryEdgeEnd::kPrematureTangency: return "premature_tangency";
    case BoundaryEdgeEnd::kJointLimitBifurcation: return "joint_limit_bifurcation";
  }
  return "?";
}

BoundaryEdgeResult plan_boundary_edge(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                                      double t_start, const JointVector& q_start, int coordinate, bool upper, bool forward,
                                      const BoundaryEdgeOptions& options) {
  const int n = chain.joint_coordinates();
  if (coordinate < 0 || coordinate >= n)
    throw InvalidInput("boundary edge: coordinate " + std::to_string(coordinate) + " is not in [0, " + std::to_string(n) + ")");
  const double t_stop = forward ? 1.0 : 0.0;
  InstantaneousOptions o = options.planner;
  o.t_start = t_start;
  o.t_stop = t_stop;
  o.presaturated = {{coordinate, upper}};
  JointVector q0 = q_start;
  const double limit = upper ? chain.upper_limit(coordinate) : chain.lower_limit(coordinate);
  if (std::abs(q0[coordinate] - limit) <= 1e-9) q0[coordinate] = limit;
  InstantaneousPlanner planner(chain, task, o);

  BoundaryEdgeResult out;
  out.edge = planner.plan(q0);
  out.t_end = out.edge.t_end;
  if (out.edge.completed()) {
    out.end = BoundaryEdgeEnd::kTaskEnd;
    out.message = "the edge reaches the task end";
    return out;
  }
  // Two edges meeting: another coordinate saturated at the end.
  const JointVector& q_end = out.edge.samples.back().q;
  for (int i = 0; i < n; ++i) {
    if (i == coordinate) continue;
    for (const bool u : {false, true}) {
      const double lim = u ? chain.upper_limit(i) : chain.lower_limit(i);
      if (std::isfinite(lim) && std::abs(q_end[i] - lim) <= options.limit_tolerance) {
        out.end = BoundaryEdgeEnd::kPrematureTwoSaturated;
        out.second_coordinate = i;
        out.second_upper = u;
        out.message = "the edge meets the limit of " + chain.coordinate_name(i) + " at t = " + format("%.6g", out.t_end);
        return out;
      }
    }
  }
  for (const auto& e : out.edge.events)
    if (e.kind == LimitEvent::Kind::kSaturate && e.coordinate != coordinate) {
      out.end = BoundaryEdgeEnd::kPrematureTwoSaturated;
      out.second_coordinate = e.coordinate;
      out.second_upper = e.upper;
      out.message = "the edge meets the limit of " + chain.coordinate_name(e.coordinate) + " at t = " + format("%.6g", e.t);
      return out;
    }
  // A tangency: release the coordinate shortly before the end and see whether a path continues.
  const double direction = forward ? 1.0 : -1.0;
  const PathSample* from = &out.edge.samples.front();
  const auto within = [&](const JointVector& q) {
    for (int i = 0; i < n; ++i)
      if (q[i] < chain.lower_limit(i) - options.limit_tolerance || q[i] > chain.upper_limit(i) + options.limit_tolerance) return false;
    return true;
  };
  for (const auto& s : out.edge.samples)
    if (direction * (out.t_end - s.t) >= options.release_backoff && within(s.q)) from = &s;
  InstantaneousOptions released = options.planner;
  released.t_start = from->t;
  released.t_stop = std::clamp(out.t_end + direction * options.release_probe, 0.0, 1.0);
  released.presaturated.clear();
  InstantaneousPlanner probe(chain, task, released);
  const InstantaneousResult r = probe.plan(from->q);
  out.released_t_end = r.t_end;
  const bool continues = r.completed() || direction * (r.t_end - out.t_end) > 0.5 * options.release_probe;
  out.end = continues ? BoundaryEdgeEnd::kJointLimitBifurcation : BoundaryEdgeEnd::kPrematureTangency;
  out.message = std::string(continues ? "a joint-limit bifurcation" : "premature termination at a tangency") + " at t = " +
                format("%.6g", out.t_end) + " (released, a path reaches t = " + format("%.6g", r.t_end) + ")";
  return out;
}

}  // namespace bb::feasible
