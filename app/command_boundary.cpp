// bbplan boundary CONFIG --out DIR [--t T]: the feasible self-motion paths at task time T and the
// boundary-edge paths (Sec. 4.4) started from each of their limit-bounded ends, forward and
// backward in time, each end classified (feasible/feasible_slice.hpp).
#include <cstdio>

#include "cli_common.hpp"
#include "commands.hpp"
#include "feasible/feasible_slice.hpp"
#include "self_motion_output.hpp"

namespace bb::app {

int run_boundary(const std::string& config_path, const std::string& out_dir, std::optional<double> t_opt, int seeds) {
  const io::Config config = io::load_config(config_path);
  const auto& chain = *config.chain;
  const auto& task = *config.task;
  const auto slice = feasible::feasible_slice(chain, task, t_opt.value_or(config.planner.t_start), config.planner, seeds);
  TaskVector x;
  task.evaluate(slice.t, x);
  nlohmann::json path_list = nlohmann::json::array(), edges = nlohmann::json::array();
  for (size_t p = 0; p < slice.paths.size(); ++p) {
    nlohmann::json pj = self_motion_json(chain, task.space(), x, slice.paths[p]);
    pj["index"] = p;
    path_list.push_back(pj);
  }
  for (const auto& e : slice.edges) {
    const auto& r = e.result;
    nlohmann::json j{{"path", e.path},
                     {"path_end", e.at_upper_end ? "psi_max" : "psi_min"},
                     {"coordinate", chain.coordinate_name(e.coordinate)},
                     {"limit", e.upper ? "upper" : "lower"},
                     {"direction", e.forward ? "forward" : "backward"},
                     {"end", feasible::to_string(r.end)},
                     {"t_end", r.t_end},
                     {"message", r.message},
                     {"q_end", vector_json(r.edge.samples.back().q)}};
    if (r.second_coordinate >= 0) j["second_coordinate"] = chain.coordinate_name(r.second_coordinate);
    edges.push_back(j);
  }
  nlohmann::json summary{{"t", slice.t}, {"self_motion_paths", path_list}, {"boundary_edges", edges}};
  add_provenance(summary, config, config_path);
  write_outputs(out_dir, summary, {});
  std::fprintf(stderr, "bbplan: %zu feasible self-motion paths at t = %.6g, %zu boundary edges -> %s\n", slice.paths.size(),
               slice.t, edges.size(), out_dir.c_str());
  return 0;
}

}  // namespace bb::app
