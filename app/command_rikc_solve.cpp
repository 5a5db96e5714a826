// bbplan solve on a 3R-VSA compliance task (Ch. 4): the route solve of global/rikc_route_solver
// on the bb-roadmap of Sec. 4.5, with the config's deform section (free or periodic ends) and
// bb.threads / bb.time_budget.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cli_common.hpp"
#include "commands.hpp"
#include "global/rikc_route_solver.hpp"
#include "rikc/actuator_map.hpp"
#include "run_control.hpp"

namespace bb::app {
namespace {

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json turns_json(const std::array<int, 3>& t) { return nlohmann::json::array({t[0], t[1], t[2]}); }

}  // namespace

bool is_rikc_solve(const io::Config& config) {
  return config.chain->kinematic_joints() == 3 && config.chain->has_vsa() && config.task->space().compliance;
}

rikc::EndConditions rikc_ends(const io::Config& config) {
  const auto b = config.deform.boundary;
  if (b == deform::PathBoundary::kFree || b == deform::PathBoundary::kPeriodic) return {b, {}, {}};
  return io::make_problem(config).ends();
}

int run_rikc_solve(const io::Config& config, const std::string& config_path, const std::string& out_dir,
                   std::optional<double> time_budget, std::optional<int> threads, bool quiet, bool every_class) {
  global::RikcSolveOptions o;
  o.cull = !every_class;
  o.dp_seed = config.bb.route_dp_seed;
  o.bound_window = config.bb.route_bound_window;
  o.deform = config.deform;
  o.ends = rikc_ends(config);
  o.boundary_edges.planner = config.planner;
  o.threads = threads ? *threads : config.bb.threads;
  const double budget = time_budget ? *time_budget : config.bb.time_budget;
  const auto r = global::rikc_solve(*config.chain, *config.task, o,
                                    command_line_control(std::isfinite(budget) ? std::optional<double>(budget) : std::nullopt, quiet));
  const auto csv = [&](std::vector<instant::PathSample> samples) {
    for (auto& s : samples) rikc::actuator_map(*config.chain, s.q, s.phi);
    return io::path_csv(*config.chain, config.task->space(), samples);
  };
  nlohmann::json routes = nlohmann::json::array();
  for (const auto& x : r.routes)
    routes.push_back({{"route", x.route},
                      {"elbow", arms::to_string(x.elbow)},
                      {"cyclic", x.cyclic},
                      {"lower_bound", x.lower_bound},
                      {"subtask_bound", x.subtask_bound},
                      {"deformed", x.deformed},
                      {"seed_cost", finite_or_null(x.seed_cost)},
                      {"dp_cost", finite_or_null(x.dp_cost)},
                      {"seed", x.seed},
                      {"cost", x.deformed ? finite_or_null(x.cost) : nlohmann::json(nullptr)},
                      {"status", deform::to_string(x.status)},
                      {"converged", x.converged},
                      {"stayed_in_class", x.stayed_in_class},
                      {"turns", turns_json(x.turns)},
                      {"nodes", x.nodes},
                      {"iterations", x.iterations},
                      {"dense_after_sparse", x.dense_after_sparse},
                      {"max_limit_violation", x.max_limit_violation},
                      {"seconds", x.seconds},
                      {"message", x.message}});
  nlohmann::json optima = nlohmann::json::array();
  for (const auto& x : r.local_optima) {
    nlohmann::json names = nlohmann::json::array();
    for (const int i : x.routes) names.push_back(r.routes[static_cast<size_t>(i)].route);
    optima.push_back({{"cost", x.cost}, {"elbow", arms::to_string(x.elbow)}, {"turns", turns_json(x.turns)}, {"routes", names}});
  }
  nlohmann::json by_elbow = nlohmann::json::object();
  for (const arms::Elbow e : {arms::Elbow::kUp, arms::Elbow::kDown}) {
    const int b = r.best_by_elbow[static_cast<size_t>(e)];
    if (b >= 0)
      by_elbow[arms::to_string(e)] = {{"cost", r.routes[static_cast<size_t>(b)].cost}, {"route", r.routes[static_cast<size_t>(b)].route},
                                      {"turns", turns_json(r.routes[static_cast<size_t>(b)].turns)}};
  }
  const bool found = r.best >= 0;
  long deformed = 0;
  for (const auto& x : r.routes) deformed += x.deformed ? 1 : 0;
  nlohmann::json summary{
      {"solver", "rikc_routes"},
      {"boundary", rikc::to_string(o.deform.boundary)},
      {"best_cost", found ? nlohmann::json(r.best_cost) : nlohmann::json(nullptr)},
      {"best_route", found ? r.routes[static_cast<size_t>(r.best)].route : ""},
      {"best_turns", found ? turns_json(r.routes[static_cast<size_t>(r.best)].turns) : nlohmann::json(nullptr)},
      {"best_by_elbow", by_elbow},
      {"certified", r.certified},
      {"every_class", every_class},
      {"terminated", r.terminated},
      {"roadmap", {{"coregular_values", r.coregular_values}, {"nodes", r.roadmap_nodes}, {"edges", r.roadmap_edges},
                   {"inconsistencies", r.roadmap_inconsistencies}, {"events", r.event_times.size()},
                   {"unpinned_event_gaps", r.unpinned_event_gaps}}},
      {"routes_total", r.routes.size()},
      {"subtask_classes", r.subtask_classes},
      {"subtask_failures", r.subtask_failures},
      {"window_bounds", r.window_bounds},
      {"window_failures", r.window_failures},
      {"promising", r.promising},
      {"routes_deformed", deformed},
      {"lower_bound_not_deformed", std::isfinite(r.lower_bound_not_deformed) ? nlohmann::json(r.lower_bound_not_deformed) : nlohmann::json(nullptr)},
      {"gap", finite_or_null(r.gap)},
      {"bound_violations", r.bound_violations},
      {"bound_repairs", r.bound_repairs},
      {"deepened_repairs", r.deepened_repairs},
      {"repaired_routes", r.repaired_routes},
      {"not_converged", r.not_converged},
      {"left_class", r.left_class},
      {"local_optima", optima},
      {"routes", routes},
      {"seconds", {{"total", r.seconds}, {"roadmap", r.roadmap_seconds}, {"subtasks", r.subtask_seconds}, {"windows", r.window_seconds},
                   {"deformations", r.deform_seconds}}}};
  add_provenance(summary, config, config_path);
  std::vector<std::pair<std::string, std::string>> files;
  if (found) files.push_back({"best_path.csv", csv(r.routes[static_cast<size_t>(r.best)].path)});
  for (size_t i = 0; i < r.local_optima.size() && i < 20; ++i)
    files.push_back({"optimum_" + std::to_string(i + 1) + ".csv", csv(r.routes[static_cast<size_t>(r.local_optima[i].routes.front())].path)});
  write_outputs(out_dir, summary, files);
  std::fprintf(stderr, "bbplan: solve: best cost %.6g (%s), %zu routes, %ld promising, %ld deformed, %zu local optima, %ld not converged, %ld left their class, gap %.3g%s%s, %.1f s -> %s\n",
               found ? r.best_cost : std::nan(""), found ? r.routes[static_cast<size_t>(r.best)].route.c_str() : "-", r.routes.size(),
               r.promising, deformed, r.local_optima.size(), r.not_converged, r.left_class, r.gap, r.certified ? " (certified)" : "",
               r.terminated ? " (terminated)" : "", r.seconds, out_dir.c_str());
  return found ? 0 : 3;
}

}  // namespace bb::app
