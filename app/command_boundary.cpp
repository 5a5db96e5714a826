// bbplan boundary CONFIG --out DIR [--t T]: the feasible self-motion paths at task time T and the
// boundary-edge paths (Sec. 4.4) started from each of their limit-bounded ends, forward and
// backward in time, each end classified.
#include <cstdio>

#include "cli_common.hpp"
#include "commands.hpp"
#include "instant/boundary_edge_planner.hpp"
#include "self_motion_output.hpp"
#include "selfmotion/manifold_search.hpp"

namespace bb::app {

int run_boundary(const std::string& config_path, const std::string& out_dir, std::optional<double> t_opt, int seeds) {
  const io::Config config = io::load_config(config_path);
  const double t = t_opt.value_or(config.planner.t_start);
  if (t < 0.0 || t > 1.0) throw InvalidInput("--t: expected a time in [0, 1], got " + std::to_string(t));
  if (seeds < 1) throw InvalidInput("--seeds: expected at least 1, got " + std::to_string(seeds));
  const auto& chain = *config.chain;
  const auto& task = *config.task;
  TaskVector x;
  task.evaluate(t, x);
  selfmotion::TraceOptions options;
  options.criterion = config.planner.criterion;
  selfmotion::SelfMotionTracer tracer(chain, task.space(), options);
  selfmotion::ManifoldSearchOptions search;
  search.seeds = seeds;
  const auto paths = selfmotion::find_self_motion_paths(tracer, x, search);
  instant::BoundaryEdgeOptions edge_options;
  edge_options.planner = config.planner;
  nlohmann::json path_list = nlohmann::json::array(), edges = nlohmann::json::array();
  for (size_t p = 0; p < paths.size(); ++p) {
    const auto& path = paths[p];
    nlohmann::json pj = self_motion_json(chain, task.space(), x, path);
    pj["index"] = p;
    path_list.push_back(pj);
    for (const bool at_upper_end : {false, true}) {
      const auto& stop = at_upper_end ? path.upper_stop() : path.lower_stop();
      if (stop.reason != selfmotion::StopReason::kLimit) continue;
      const JointVector q = path.configuration(at_upper_end ? path.upper_bound() : path.lower_bound());
      for (const bool forward : {true, false}) {
        if ((forward && t >= 1.0) || (!forward && t <= 0.0)) continue;
        const auto r = instant::plan_boundary_edge(chain, task, t, q, stop.coordinate, stop.upper, forward, edge_options);
        nlohmann::json e{{"path", p},
                         {"path_end", at_upper_end ? "psi_max" : "psi_min"},
                         {"coordinate", chain.coordinate_name(stop.coordinate)},
                         {"limit", stop.upper ? "upper" : "lower"},
                         {"direction", forward ? "forward" : "backward"},
                         {"end", instant::to_string(r.end)},
                         {"t_end", r.t_end},
                         {"message", r.message},
                         {"q_end", vector_json(r.edge.samples.back().q)}};
        if (r.second_coordinate >= 0) e["second_coordinate"] = chain.coordinate_name(r.second_coordinate);
        edges.push_back(e);
      }
    }
  }
  nlohmann::json summary{{"t", t}, {"self_motion_paths", path_list}, {"boundary_edges", edges}};
  add_provenance(summary, config, config_path);
  write_outputs(out_dir, summary, {});
  std::fprintf(stderr, "bbplan: %zu feasible self-motion paths at t = %.6g, %zu boundary edges -> %s\n", paths.size(), t,
               edges.size(), out_dir.c_str());
  return 0;
}

}  // namespace bb::app
