#include "io/global_summaries.hpp"

#include <cmath>
#include <sstream>

namespace bb::io {
namespace {

using nlohmann::json;

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// N_h of a sub-task roadmap, or the classes of each start node where they differ (a fixed end).
json per_start_node(const roadmap::SubtaskRoadmap& r) {
  if (r.symmetric()) return r.classes_per_start_node();
  return r.classes_per_node();
}

}  // namespace

nlohmann::json roadmap_summary(const roadmap::BifurcationModel& model, const roadmap::Roadmap& r, rikc::PathBoundary boundary,
                               double time_shift) {
  nlohmann::json times = nlohmann::json::array(), conditions = nlohmann::json::array(), labels = nlohmann::json::array(),
                 details = nlohmann::json::array(), nodes = nlohmann::json::array();
  for (const auto& c : r.coregular_values) times.push_back(c.t), conditions.push_back(c.condition);
  for (int k = 0; k < r.graph->subtask_count(); ++k) {
    const auto& s = r.subtasks[static_cast<size_t>(k)];
    const auto& p = r.graph->subtasks()[static_cast<size_t>(k)];
    labels.push_back(p.roadmap.label());
    details.push_back({{"label", p.roadmap.label()}, {"t0", s.t0}, {"t1", s.t1}, {"w_sheet", s.sheet + 1},
                       {"manifolds", p.roadmap.manifolds}, {"connection_paths", model.connection_paths(s.sheet)},
                       {"classes_per_start_node", per_start_node(p.roadmap)}, {"edges", p.roadmap.edges.size()}});
  }
  const auto& g = r.graph->graph();
  for (const auto v : boost::make_iterator_range(boost::vertices(g))) {
    const auto& p = r.node_paths[static_cast<size_t>(g[v].layer)][static_cast<size_t>(g[v].branch)];
    nodes.push_back({{"name", g[v].name}, {"layer", g[v].layer}, {"t", g[v].t}, {"closed", p.closed()}, {"length", p.length()}});
  }
  const auto by_formula = r.graph->count_classes_by_formula(), by_traversal = r.graph->count_classes_by_traversal();
  nlohmann::json summary{{"model", model.name()},
                         {"boundary", rikc::to_string(boundary)},
                         {"time_shift", time_shift},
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
  return summary;
}

// One row per sample of every node's self-motion path: layer, branch, psi, then the coordinates.
std::string node_paths_csv(const rikc::PlanarChain& chain, const roadmap::Roadmap& r) {
  std::ostringstream out;
  out.precision(12);
  out << "layer,branch,t,psi";
  for (int i = 0; i < chain.joint_coordinates(); ++i) out << "," << chain.coordinate_name(i);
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

nlohmann::json solve_summary(const global::SolveResult& r, const global::SolveOptions& o, rikc::PathBoundary boundary) {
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
      {"boundary", rikc::to_string(boundary)},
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
      {"left_at_boundary", r.left_at_boundary},
      {"slips_redeformed", r.slips_redeformed},
      {"deformations_ahead", r.deformations_ahead},
      {"deformations_ahead_discarded", r.deformations_ahead_discarded},
      {"whole_node_paths", {{"served", r.whole_node_paths_served}, {"components", r.whole_node_path_components}, {"unseeded", r.whole_node_paths_unseeded}}},
      {"culled_by_window_bounds", r.culled_by_window_bounds},
      {"bound_repairs", r.bound_repairs},
      {"deepened_repairs", r.deepened_repairs},
      {"repair_rounds", r.repair_rounds},
      {"worst_bound_violation", r.worst_bound_violation},
      {"unsearched_classes", r.unsearched_classes},
      {"unsearched", unsearched},
      {"window_bounds", {{"window", o.bound_window}, {"computed", r.window_bounds_computed}, {"failed", r.window_bounds_failed},
                         {"lowered_by_least_travel", r.window_bounds_lowered_by_least_travel}}},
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
                          {"deformations", st.deformations}, {"left_class", st.left_class}, {"at_boundary", st.at_boundary}, {"not_converged", st.not_converged}}},
      {"seconds", {{"roadmap", r.seconds.roadmap}, {"seeds", r.seconds.seeds}, {"subtask_deformation", r.seconds.subtask_deformation},
                   {"window_bounds", r.seconds.window_bounds},
                   {"priming_dp", r.seconds.priming_dp}, {"bound_repair", r.seconds.bound_repair},
                   {"join", r.seconds.join}, {"deformation", r.seconds.deformation}, {"total", r.seconds.total}}}};
  return summary;
}

nlohmann::json multistart_summary(const global::MultistartResult& r) {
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
  return summary;
}

nlohmann::json dp_summary(const global::DpResult& r, const global::DpOptions& dp) {
  nlohmann::json summary{{"best_cost", finite_or_null(r.cost)},
                         {"grid_cost", finite_or_null(r.grid_cost)},
                         {"costs", {{"grid", finite_or_null(r.grid_cost)}, {"deformed", finite_or_null(r.cost)}}},
                         {"deformed", r.deformed},
                         {"terminated", r.terminated},
                         {"route", r.route},
                         {"states", r.states},
                         {"times", dp.times},
                         {"spacing", dp.spacing},
                         {"seconds", {{"grid", r.seconds_grid}, {"dp", r.seconds_dp}, {"deformation", r.seconds_deformation},
                                      {"total", r.seconds_total}}}};
  return summary;
}

}  // namespace bb::io
