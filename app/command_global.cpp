// bbplan roadmap / solve / multistart / dp: the bb-roadmap (Step 1), the bifurcation branch
// algorithm (Sec. 3.3) and its two baselines, all with the same cost and the same deformation.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "global/solver.hpp"
#include "global/dynamic_programming.hpp"
#include "global/multistart.hpp"
#include "cli_common.hpp"
#include "run_control.hpp"
#include "commands.hpp"
#include "global/rikc_dynamic_programming.hpp"
#include "global/rikc_multistart.hpp"
#include "rikc/actuator_map.hpp"
#include "arms/arm_factory.hpp"
#include "io/global_summaries.hpp"

namespace bb::app {
namespace {

std::string csv(const io::Config& config, global::Samples samples) {
  for (auto& s : samples) rikc::actuator_map(*config.chain, s.q, s.phi);
  return io::path_csv(*config.chain, config.task->space(), samples);
}

}  // namespace

int run_roadmap(const std::string& config_path, const std::string& out_dir, std::optional<double> time_budget) {
  if (time_budget && !(*time_budget > 0.0)) throw InvalidInput("--time-budget: expected a positive number of seconds");
  const auto t0 = std::chrono::steady_clock::now();
  const io::Config config = io::load_config(config_path);
  const auto model = arms::bifurcation_model_for(*config.chain, config.task->space());
  const rikc::Problem problem = io::make_problem(config);
  const global::BoundaryTask bt = global::boundary_task(problem, *model, global::for_problem(config.bb, problem));
  const RunControl control = command_line_control(time_budget, true);
  const roadmap::Roadmap r = roadmap::build_roadmap(*config.chain, bt.task, *model, bt.roadmap, control.stop);
  if (!r.complete) {  // stopped by the budget or Ctrl-C: no roadmap to write, the summary says so
    nlohmann::json summary{{"status", "terminated"},
                           {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
    add_provenance(summary, config, config_path);
    write_outputs(out_dir, summary, {});
    std::fprintf(stderr, "bbplan: roadmap: stopped (time budget or Ctrl-C) before the roadmap was complete -> %s\n", out_dir.c_str());
    return 3;
  }
  nlohmann::json summary = io::roadmap_summary(*model, r, config.deform.boundary, bt.shift);
  const auto by_formula = summary["homotopy_classes"].get<std::uint64_t>(), by_traversal = summary["homotopy_classes_traversal"].get<std::uint64_t>();
  add_provenance(summary, config, config_path);
  std::ostringstream dot;
  r.graph->write_dot(dot);
  write_outputs(out_dir, summary, {{"roadmap.dot", dot.str()}, {"node_paths.csv", io::node_paths_csv(*config.chain, r)}});
  std::fprintf(stderr, "bbplan: roadmap: %zu coregular values, %d sub-tasks, %lu homotopy classes (traversal %lu) -> %s\n",
               r.coregular_values.size(), r.graph->subtask_count(), static_cast<unsigned long>(by_formula),
               static_cast<unsigned long>(by_traversal), out_dir.c_str());
  return by_formula == by_traversal ? 0 : 1;
}

int run_solve(const std::string& config_path, const std::string& out_dir, std::optional<double> time_budget,
              std::optional<int> threads, bool quiet, bool every_class) {
  const io::Config config = io::load_config(config_path);
  if (is_rikc_solve(config)) return run_rikc_solve(config, config_path, out_dir, time_budget, threads, quiet, every_class);
  if (every_class) throw InvalidInput("--every-class: only for the Ch. 4 solve of a 3R-VSA compliance task");
  global::SolveOptions o = config.bb;
  if (threads) {
    if (*threads < 0) throw InvalidInput("--threads: expected 0 (every core) or more threads");
    o.threads = *threads;
  }
  if (time_budget) {
    if (!(*time_budget > 0.0)) throw InvalidInput("--time-budget: expected a positive number of seconds");
    o.time_budget = *time_budget;
  }
  const global::SolveResult r = global::solve(io::make_problem(config), o, command_line_control(std::nullopt, quiet));
  nlohmann::json summary = io::solve_summary(r, o, config.deform.boundary);
  add_provenance(summary, config, config_path);
  std::vector<std::pair<std::string, std::string>> files{{"best_path.csv", csv(config, r.best_path)}};
  for (size_t i = 0; i < r.local_optima.size() && i < 20; ++i)
    files.push_back({"optimum_" + std::to_string(i + 1) + ".csv", csv(config, r.local_optima[i].path)});
  write_outputs(out_dir, summary, files);
  std::fprintf(stderr,
               "bbplan: solve: best cost %.6g (%s), %lu classes, %lu promising (%lu after window bounds), %ld deformed, gap %.3g%s, %.1f s -> %s\n",
               r.best_cost, r.best_route.c_str(), static_cast<unsigned long>(r.homotopy_classes),
               static_cast<unsigned long>(r.promising_classes), static_cast<unsigned long>(r.promising_after_window_bounds),
               r.deformed_classes, r.gap,
               r.certified ? " (certified)" : r.certified_without_left ? " (certified without the classes every deformation left)" : "",
               r.seconds.total, out_dir.c_str());
  if (!std::isfinite(r.best_cost)) {  // an outcome, not bad input: the summary says what was tried
    std::fprintf(stderr, "bbplan: solve: no complete path was found (%ld initial paths failed, %ld classes tried; %s)\n",
                 r.initial_path_failures, r.deformed_classes, global::to_string(r.stop));
    return 3;
  }
  return 0;
}

int run_multistart(const std::string& config_path, const std::string& out_dir, std::optional<int> seeds,
                   std::optional<double> time_budget, bool quiet) {
  const io::Config config = io::load_config(config_path);
  global::MultistartOptions ms = config.multistart;
  if (seeds) ms.seeds = *seeds;
  if (time_budget) {
    if (!(*time_budget > 0.0)) throw InvalidInput("--time-budget: expected a positive number of seconds");
    ms.time_budget = *time_budget;
  }
  // a 3R-VSA compliance task (Ch. 4): the seeds on its start's feasible self-motion paths, free or
  // periodic ends; otherwise the Ch. 3 baseline on the bifurcation model's roadmap
  const auto r = is_rikc_solve(config)
                     ? global::rikc_multistart(*config.chain, *config.task, config.deform, ms, command_line_control(std::nullopt, quiet),
                                               rikc_ends(config))
                     : global::multistart(io::make_problem(config), config.bb, ms, command_line_control(std::nullopt, quiet));
  nlohmann::json summary = io::multistart_summary(r);
  add_provenance(summary, config, config_path);
  write_outputs(out_dir, summary, {{"best_path.csv", csv(config, r.best_path)}});
  std::fprintf(stderr, "bbplan: multistart: %d seeds, %zu distinct optima, best cost %.6g, %.1f s -> %s\n", r.seeds,
               r.distinct_optima.size(), r.best_cost, r.seconds_total, out_dir.c_str());
  if (!std::isfinite(r.best_cost)) {  // an outcome, not bad input
    std::fprintf(stderr, "bbplan: multistart: no seed gave a complete deformed path (%s)\n", r.stop_reason());
    return 3;
  }
  return 0;
}

int run_dp(const std::string& config_path, const std::string& out_dir, std::optional<double> time_budget, bool quiet) {
  const io::Config config = io::load_config(config_path);
  if (time_budget && !(*time_budget > 0.0)) throw InvalidInput("--time-budget: expected a positive number of seconds");
  // a 3R-VSA compliance task (Ch. 4): the roadmap-free grid over both elbow poses, any ends;
  // otherwise the Ch. 3 ladder graph on the self-motion manifolds, free ends
  const auto control = command_line_control(time_budget, quiet);
  const auto r = is_rikc_solve(config)
                     ? global::rikc_dynamic_programming(*config.chain, *config.task, config.deform, rikc_ends(config), config.dp, control)
                     : global::dynamic_programming(io::make_problem(config), config.bb, config.dp, control);
  nlohmann::json summary = io::dp_summary(r, config.dp);
  add_provenance(summary, config, config_path);
  write_outputs(out_dir, summary, {{"grid_path.csv", csv(config, r.grid_path)}, {"best_path.csv", csv(config, r.path)}});
  std::fprintf(stderr, "bbplan: dp: grid cost %.6g, deformed %.6g, %ld states, %.1f s%s -> %s\n", r.grid_cost, r.cost, r.states,
               r.seconds_total, r.terminated ? " (terminated)" : "", out_dir.c_str());
  if (!r.deformed) {  // an outcome, not bad input
    std::fprintf(stderr, "bbplan: dp: %s\n", r.terminated ? "terminated before the deformed path was complete"
                                                           : "the deformation of the best grid path did not converge");
    return 3;
  }
  return 0;
}

}  // namespace bb::app
