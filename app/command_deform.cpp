// bbplan deform CONFIG --initial path.csv --out DIR: the path deformation of Sec. 3.6 on
// self-motion paths, with the `deform` section of the config.
#include <cstdio>

#include "cli_common.hpp"
#include "commands.hpp"
#include "run_control.hpp"
#include "rikc/actuator_map.hpp"

namespace bb::app {

int run_deform(const std::string& config_path, const std::string& initial_path, const std::string& out_dir,
               std::optional<double> time_budget) {
  if (time_budget && !(*time_budget > 0.0)) throw InvalidInput("--time-budget: expected a positive number of seconds");
  const io::Config config = io::load_config(config_path);
  const auto& chain = *config.chain;
  const auto& task = *config.task;
  const auto initial = io::read_path_csv(initial_path, chain);
  const deform::DeformOutcome r =
      deform::deform_path(chain, task, initial, config.deform, command_line_control(time_budget, true).stop);
  // the user's initial path: a node that cannot be put on the task is bad input
  if (!deform::reached_optimiser(r.status)) throw InvalidInput("--initial: " + r.message);
  if (r.path.empty()) {  // stopped before the first round ended: nothing to write but the verdict
    std::fprintf(stderr, "bbplan: deform: stopped (time budget or Ctrl-C) before a deformed path existed: %s\n", r.message.c_str());
    return 3;
  }
  nlohmann::json at_bound = nlohmann::json::array();
  for (double t : r.nodes_at_bound) at_bound.push_back(t);
  nlohmann::json summary{{"cost_initial", r.cost_initial},
                         {"cost", r.cost},
                         {"iterations", r.iterations},
                         {"dense_after_sparse", r.dense_after_sparse},
                         {"nodes", r.nodes},
                         {"max_task_error", r.max_task_error},
                         {"task_error", r.task_error},
                         {"max_limit_violation", r.max_limit_violation},
                         {"converged", r.converged},
                         {"status", deform::to_string(r.status)},
                         {"optimizer_status", r.optimizer_status},
                         {"at_bound", at_bound},
                         {"recentrings", r.recentrings},
                         {"refinements", r.refinements},
                         {"min_relative_singular", r.min_relative_singular},
                         {"stayed_in_class", r.stayed_in_class},
                         {"boundary", deform::to_string(config.deform.boundary)},
                         {"optimizer", deform::to_string(config.deform.optimizer)},
                         {"seconds", r.seconds},
                         {"initial_path", initial_path}};
  add_provenance(summary, config, config_path);
  write_outputs(out_dir, summary,
                {{"path.csv", io::path_csv(chain, task.space(), r.path)},
                 {"nodes.csv", io::path_csv(chain, task.space(), [&] {
                    auto nodes = r.node_configurations;
                    for (auto& s : nodes) rikc::actuator_map(chain, s.q, s.phi);
                    return nodes;
                  }())}});
  std::fprintf(stderr, "bbplan: deformed %s: cost %.6g -> %.6g, %d nodes, %d iterations, task error %.2e, %.3f s -> %s\n",
               r.converged ? "(converged)" : r.status == deform::DeformStatus::kTerminated ? "(terminated, NOT converged)" : "(NOT converged)", r.cost_initial, r.cost, r.nodes, r.iterations, r.task_error,
               r.seconds, out_dir.c_str());
  return 0;
}

}  // namespace bb::app
