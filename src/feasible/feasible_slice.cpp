#include "feasible/feasible_slice.hpp"

#include <string>

namespace bb::feasible {

FeasibleSlice feasible_slice(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task, double t,
                             const instant::InstantaneousOptions& planner, int seeds, const TerminationCondition& stop) {
  if (!(t >= 0.0 && t <= 1.0)) throw InvalidInput("--t: expected a time in [0, 1], got " + std::to_string(t));
  if (seeds < 1) throw InvalidInput("--seeds: expected at least 1, got " + std::to_string(seeds));
  FeasibleSlice out;
  out.t = t;
  TaskVector x;
  task.evaluate(t, x);
  selfmotion::TraceOptions trace;
  trace.criterion = planner.criterion;
  selfmotion::SelfMotionTracer tracer(chain, task.space(), trace);
  selfmotion::ManifoldSearchOptions search;
  search.seeds = seeds;
  out.paths = selfmotion::find_self_motion_paths(tracer, x, search, stop);
  BoundaryEdgeOptions edge_options;
  edge_options.planner = planner;
  for (size_t p = 0; p < out.paths.size(); ++p) {
    const auto& path = out.paths[p];
    for (const bool at_upper_end : {false, true}) {
      const auto& end = at_upper_end ? path.upper_stop() : path.lower_stop();
      if (end.reason != selfmotion::StopReason::kLimit) continue;
      const JointVector q = path.configuration(at_upper_end ? path.upper_bound() : path.lower_bound());
      for (const bool forward : {true, false}) {
        if ((forward && t >= 1.0) || (!forward && t <= 0.0)) continue;
        if (stop.should_stop()) {
          out.complete = false;
          return out;
        }
        out.edges.push_back({static_cast<int>(p), at_upper_end, end.coordinate, end.upper, forward,
                             plan_boundary_edge(chain, task, t, q, end.coordinate, end.upper, forward, edge_options)});
      }
    }
  }
  if (stop.should_stop()) out.complete = false;  // the search may have been cut short
  return out;
}

}  // namespace bb::feasible
