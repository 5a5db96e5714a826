// bbplan roadmap / solve / multistart / dp: the bb-roadmap (Step 1), the bifurcation branch
// algorithm (Sec. 3.3) and its two baselines, all with the same cost and the same deformation.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "global/solver.hpp"
#include "global/dynamic_programming.hpp"
#include "global/multistart.hpp"
#include "cli_common.hpp"
#include "run_control.hpp"
#include "commands.hpp"
#include "rikc/actuator_map.hpp"
#include "arms/arm_factory.hpp"

namespace bb::app {
namespace {

// N_h of a sub-task roadmap, or the classes of each start node where they differ (a fixed end).
nlohmann::json per_start_node(const roadmap::SubtaskRoadmap& r) {
  if (r.symmetric()) return r.classes_per_start_node();
  return r.classes_per_node();
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string csv(const io::Config& config, global::Samples samples) {
  for (auto& s : samples) rikc::actuator_map(*config.chain, s.q, s.phi);
  return io::path_csv(*config.chain, config.task->space(), samples);
}

// One row per sample of every node's self-motion path: layer, branch, psi, then the coordinates.
std::string node_paths_csv(const io::Config& config, const roadmap::Roadmap& r) {
  std::ostringstream out;
  out.precision(12);
  out << "layer,branch,t,psi";
  for (int i = 0; i < config.chain->joint_coordinates(); ++i) out << "," << config.chain->coordinate_name(i);
  out << "\n";
  for (size_t layer = 0; layer < r.node_paths.size(); ++layer)
    for (size_t b = 0; b < r.node_paths[layer].size(); ++b) {
      const auto& p = r.node_paths[layer][b];
      const int n = 200;
      for (int i = 0; i <= n; ++i) {
        const double psi = p.lower_bound() + p.length() * i / n;
        const JointVector q = p.configuration(psi);
        out << layer << "," << b << "," << r.graph->layer_times()[layer] << "," << psi;
        for (Eigen::Index j = 0; j < q.size(); ++j) out << "," << q[j];
        out << "\n";
      }
    }
  return out.str();
}

}  // namespace

int run_roadmap(const std::string& config_path, const std::string& out_dir) {
  const io::Config config = io::load_config(config_path);
  const auto model = arms::bifurcation_model_for(*config.chain, config.task->space());
  const rikc::Problem problem = io::make_problem(config);
  const global::BoundaryTask bt = global::boundary_task(problem, *model, global::for_problem(config.bb, problem));
  const roadmap::Roadmap r = roadmap::build_roadmap(*config.chain, bt.task, *model, bt.roadmap);
  nlohmann::json times = nlohmann::json::array(), conditions = nlohmann::json::array(), labels = nlohmann::json::array(),
                 details = nlohmann::json::array(), nodes = nlohmann::json::array();
  for (const auto& c : r.coregular_values) times.push_back(c.t), conditions.push_back(c.condition);
  for (int k = 0; k < r.graph->subtask_count(); ++k) {
    const auto& s = r.subtasks[static_cast<size_t>(k)];
    const auto& p = r.graph->subtasks()[static_cast<size_t>(k)];
    labels.push_back(p.roadmap.label());
    details.push_back({{"label", p.roadmap.label()}, {"t0", s.t0}, {"t1", s.t1}, {"w_sheet", s.sheet + 1},
                       {"manifolds", p.roadmap.manifolds}, {"connection_paths", model->connection_paths(s.sheet)},
                       {"classes_per_start_node", per_start_node(p.roadmap)}, {"edges", p.roadmap.edges.size()}});
  }
  const auto& g = r.graph->graph();
  for (const auto v : boost::make_iterator_range(boost::vertices(g))) {
    const auto& p = r.node_paths[static_cast<size_t>(g[v].layer)][static_cast<size_t>(g[v].branch)];
    nodes.push_back({{"name", g[v].name}, {"layer", g[v].layer}, {"t", g[v].t}, {"closed", p.closed()}, {"length", p.length()}});
  }
  const auto by_formula = r.graph->count_classes_by_formula(), by_traversal = r.graph->count_classes_by_traversal();
  nlohmann::json summary{{"model", model->name()},
                         {"boundary", deform::to_string(config.bb.deform.boundary)},
                         {"time_shift", bt.shift},
                         {"closed", r.graph->closed()},
                         {"coregular_times", times},
                         {"coregular_conditions", conditions},
                         {"subtasks", labels},
                         {"subtask_details", details},
                         {"nodes", boost::num_vertices(g)},
                         {"edges", boost::num_edges(g)},
                         {"node_list", nodes},
                         {"homotopy_classes", by_formula},
                         {"homotopy_classes_traversal", by_traversal}};
  add_provenance(summary, config, config_path);
  std::ostringstream dot;
  r.graph->write_dot(dot);
  write_outputs(out_dir, summary, {{"roadmap.dot", dot.str()}, {"node_paths.csv", node_paths_csv(config, r)}});
  std::fprintf(stderr, "bbplan: roadmap: %zu coregular values, %d sub-tasks, %lu homotopy classes (traversal %lu) -> %s\n",
               r.coregular_values.size(), r.graph->subtask_count(), static_cast<unsigned long>(by_formula),
               static_cast<unsigned long>(by_traversal), out_dir.c_str());
  return by_formula == by_traversal ? 0 : 1;
}

int run_solve(const std::string& config_path, const std::string& out_dir, std::optional<double> time_budget, bool quiet) {
  const io::Config config = io::load_config(config_path);
  global::SolveOptions o = config.bb;
  if (time_budget) {
    if (!(*time_budget > 0.0)) throw InvalidInput("--time-budget: expected a positive number of seconds");
    o.time_budget = *time_budget;
  }
  const global::SolveResult r = global::solve(io::make_problem(config), o, command_line_control(std::nullopt, quiet));
  nlohmann::json optima = nlohmann::json::array(), subtasks = nlohmann::json::array();
  for (const auto& l : r.local_optima)
    optima.push_back({{"route", l.route}, {"edges", l.edges}, {"cost", l.cost}, {"lower_bound", l.lower_bound}});
  for (const auto& s : r.subtasks)
    subtasks.push_back({{"label", s.label}, {"t0", s.t0}, {"t1", s.t1}, {"classes", s.classes}, {"seeded", s.seeded},
                        {"with_optimum", s.with_optimum}, {"optima", s.optima}, {"best", s.best}});
  nlohmann::json unsearched = nlohmann::json::array();
  for (const auto& u : r.unsearched) unsearched.push_back({{"route", u.route}, {"lower_bound", u.lower_bound}, {"reason", u.reason}});
  const auto& st = r.subtask_stats;
  nlohmann::json summary{
      {"best_cost", finite_or_null(r.best_cost)},
      {"best_route", r.best_route},
      {"boundary", deform::to_string(o.deform.boundary)},
      {"time_shift", r.time_shift},
      {"homotopy_classes", r.homotopy_classes},
      {"homotopy_classes_traversal", r.homotopy_classes_traversal},
      {"promising_classes", r.promising_classes},
      {"promising_after_window_bounds", r.promising_after_window_bounds},
      {"promising_counted", r.promising_counted},
      {"deformed_classes", r.deformed_classes},
      {"complete_deformations", r.complete_deformations},
      {"initial_path_failures", r.initial_path_failures},
      {"left_class", r.left_class},
      {"culled_by_window_bounds", r.culled_by_window_bounds},
      {"unsearched_classes", r.unsearched_classes},
      {"unsearched", unsearched},
      {"window_bounds", {{"window", o.bound_window}, {"computed", r.window_bounds_computed}, {"failed", r.window_bounds_failed}}},
      {"lower_bound", finite_or_null(r.lower_bound_not_deformed)},
      {"gap", finite_or_null(r.gap)},
      {"certified", r.certified},
      {"lower_bound_without_left", finite_or_null(r.lower_bound_without_left)},
      {"certified_without_left", r.certified_without_left},
      {"stop_reason", global::to_string(r.stop)},
      {"terminated_in", r.terminated_in},
      {"local_optima", optima},
      {"subtasks", subtasks},
      {"subtask_search", {{"attempts", st.attempts}, {"seeds", st.seeds}, {"cycles", st.cycles},
                          {"deformations", st.deformations}, {"left_class", st.left_class}, {"not_converged", st.not_converged}}},
      {"seconds", {{"roadmap", r.seconds.roadmap}, {"seeds", r.seconds.seeds}, {"subtask_deformation", r.seconds.subtask_deformation},
                   {"window_bounds", r.seconds.window_bounds},
                   {"join", r.seconds.join}, {"deformation", r.seconds.deformation}, {"total", r.seconds.total}}}};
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
  const auto r = global::multistart(io::make_problem(config), config.bb, ms, command_line_control(std::nullopt, quiet));
  nlohmann::json optima = nlohmann::json::array();
  for (const auto& o : r.distinct_optima) optima.push_back({{"route", o.route}, {"cost", o.cost}, {"seeds", o.seeds}});
  nlohmann::json summary{{"best_cost", finite_or_null(r.best_cost)},
                         {"best_route", r.best_route},
                         {"distinct_optima", optima},
                         {"costs", r.costs},
                         {"seeds", r.seeds},
                         {"completed", r.completed},
                         {"deformed", r.deformed},
                         {"initial_cost_min", finite_or_null(r.initial_cost_min)},
                         {"initial_cost_max", r.initial_cost_max},
                         {"stop_reason", r.stop_reason()},
                         {"seconds", {{"roadmap", r.seconds_roadmap}, {"instantaneous", r.seconds_instantaneous},
                                      {"deformation", r.seconds_deformation}, {"total", r.seconds_total}}}};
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
  const auto r = global::dynamic_programming(io::make_problem(config), config.bb, config.dp, command_line_control(time_budget, quiet));
  nlohmann::json summary{{"best_cost", finite_or_null(r.cost)},
                         {"grid_cost", finite_or_null(r.grid_cost)},
                         {"costs", {{"grid", finite_or_null(r.grid_cost)}, {"deformed", finite_or_null(r.cost)}}},
                         {"deformed", r.deformed},
                         {"terminated", r.terminated},
                         {"route", r.route},
                         {"states", r.states},
                         {"times", config.dp.times},
                         {"spacing", config.dp.spacing},
                         {"seconds", {{"grid", r.seconds_grid}, {"dp", r.seconds_dp}, {"deformation", r.seconds_deformation},
                                      {"total", r.seconds_total}}}};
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
