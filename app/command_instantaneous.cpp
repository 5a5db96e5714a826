// bbplan instantaneous CONFIG --out DIR: instantaneous resolution (Ch. 2) of the config's task.
#include <chrono>
#include <cstdio>

#include "cli_common.hpp"
#include "commands.hpp"

namespace bb::app {

int run_instantaneous(const std::string& config_path, const std::string& out_dir) {
  const auto t0 = std::chrono::steady_clock::now();
  const io::Config config = io::load_config(config_path);
  if (!config.start) throw io::ConfigError("start: required key is missing (the start configuration)");
  const auto projection =
      instant::project_onto_task(*config.chain, *config.task, config.planner.t_start, *config.start, config.projection);
  instant::InstantaneousPlanner planner(*config.chain, *config.task, config.planner);
  const auto result = planner.plan(projection.q);
  if (result.reason == instant::TerminationReason::kSingular && result.samples.size() == 1)
    throw InvalidInput("start: " + result.message);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json summary = io::instantaneous_summary(*config.chain, result, projection);
  summary["seconds"] = seconds;
  summary["planner"] = io::planner_options_json(*config.chain, config.planner);
  add_provenance(summary, config, config_path);
  write_outputs(out_dir, summary, {{"path.csv", io::path_csv(*config.chain, config.task->space(), result.samples)}});
  std::fprintf(stderr, "bbplan: %s at t = %.6g (%s), cost %.6g, max task error %.2e, %zu events, %.3f s -> %s\n",
               summary["status"].get<std::string>().c_str(), result.t_end, result.message.c_str(), result.cost,
               result.max_task_error, result.events.size(), seconds, out_dir.c_str());
  return 0;
}

}  // namespace bb::app
