// bbplan manifolds CONFIG --out DIR: the RIKC solution space of a 3R-VSA on a particle-planar
// compliance task in closed form (Sec. 4.2-4.3): the eight open self-motion manifolds and their
// twist alignments over the task, the feasible self-motion paths of the task ends (S and T), every
// coregular value with its compliance self-motion and singular configuration, and the feasible
// surface sampled over (t, psi) (Figs. 4.10b-4.11b).
#include <cstdio>
#include <map>
#include <sstream>

#include "arms/planar_3r_vsa/rikc_coregular_values.hpp"
#include "arms/planar_3r_vsa/rikc_joint_limit_bifurcations.hpp"
#include "arms/planar_3r_vsa/rikc_roadmap.hpp"
#include "arms/planar_3r_vsa/sampled_solution_surface.hpp"
#include "arms/planar_3r_vsa/surface_classes.hpp"
#include "cli_common.hpp"
#include "commands.hpp"

namespace bb::app {

namespace {

nlohmann::json bound_json(const arms::RikcPathBound& b, const rikc::PlanarChain& chain) {
  return {{"psi", b.psi},
          {"saturated", b.coordinate < 0 ? "alignment" : chain.coordinate_name(b.coordinate)},
          {"at_upper_limit", b.at_upper_limit}};
}

nlohmann::json end_paths_json(const arms::RikcSelfMotionManifolds& m, const rikc::TaskManipulationPath& task, double t,
                              rikc::Criterion criterion) {
  TaskVector x;
  task.evaluate(t, x);
  m.require_dexterous(Vector2(x[0], x[1]), t);
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : m.feasible_paths(x)) {
    JointVector middle;  // a configuration inside the path, e.g. for a config's `start`
    (void)m.configuration(x, p.elbow, 0.5 * (p.lower.psi + p.upper.psi), middle);
    out.push_back({{"manifold", p.manifold},
                   {"elbow", arms::to_string(p.elbow)},
                   {"lower", bound_json(p.lower, m.chain())},
                   {"upper", bound_json(p.upper, m.chain())},
                   {"length", m.length(x, p, criterion)},
                   {"middle", vector_json(middle)}});
  }
  return out;
}

}  // namespace

int run_manifolds(const std::string& config_path, const std::string& out_dir, int times, int psi_samples, int class_times) {
  const io::Config config = io::load_config(config_path);
  const auto range = [](const char* flag, int value, int lo, int hi) {
    if (value < lo || value > hi)
      throw InvalidInput(std::string(flag) + ": expected " + std::to_string(lo) + " to " + std::to_string(hi) + ", got " +
                         std::to_string(value));
  };
  range("--times", times, 2, 100000);
  range("--psi", psi_samples, 8, 100000);
  range("--class-times", class_times, 2, 100000);
  if (2.0 * times * psi_samples > 2e7)
    throw InvalidInput("--times x --psi: expected at most 10^7 samples per elbow, got " + std::to_string(static_cast<long long>(times) * psi_samples));
  const auto& space = config.task->space();
  if (space.kind != rikc::TaskKind::kParticlePlanar || !space.compliance)
    throw InvalidInput("manifolds: needs a particle_planar task with compliance (task.space: particle_planar and "
                       "task.compliance), got a " + space.name() + " task" + (space.compliance ? "" : " without compliance"));
  const arms::RikcSelfMotionManifolds m(*config.chain);
  const auto& task = *config.task;
  const auto values = arms::rikc_coregular_values(m, task);
  arms::SurfaceSamplingOptions sampling;
  sampling.times = times;
  sampling.psi_samples = psi_samples;
  const auto surface = arms::sample_solution_surface(m, task, sampling);

  nlohmann::json coregular = nlohmann::json::array();
  int feasible = 0;
  for (const auto& v : values) {
    feasible += v.feasible ? 1 : 0;
    coregular.push_back({{"t", v.t},
                         {"elbow", arms::to_string(v.elbow)},
                         {"alignment", arms::to_string(v.alignment)},
                         {"tangency", v.tangency},
                         {"slope", v.slope},
                         {"psi", v.psi},
                         {"manifold_below", v.manifold_below},
                         {"manifold_above", v.manifold_above},
                         {"aligned", {v.aligned_i + 1, v.aligned_j + 1}},
                         {"independent", v.independent + 1},
                         {"alpha", v.alpha},
                         {"combined_compliance", v.combined_compliance},
                         {"independent_compliance", v.independent_compliance},
                         {"psi_c_range", {v.psi_c_min, v.psi_c_max}},
                         {"psi_c_singular", v.psi_c_singular},
                         {"singular_configuration", vector_json(v.singular)},
                         {"singular_value_ratio", v.singular_value_ratio},
                         {"singularity_located", v.singularity_located},
                         {"feasible", v.feasible}});
  }
  std::ostringstream alignments;
  alignments.precision(12);
  alignments << "t,elbow,alignment,psi\n";
  for (const double t : surface.times) {
    TaskVector x;
    task.evaluate(t, x);
    for (const auto elbow : {arms::Elbow::kUp, arms::Elbow::kDown})
      for (int c = 0; c < 4; ++c) {
        const auto a = static_cast<arms::TwistAlignment>(c);
        alignments << t << ',' << arms::to_string(elbow) << ',' << arms::to_string(a) << ','
                   << wrap_angle(m.alignment_configuration(Vector2(x[0], x[1]), elbow, a).sum()) << '\n';
      }
  }
  std::ostringstream csv;  // feasible samples only: the rest of the grid is infeasible
  csv.precision(10);
  csv << "t,elbow,psi,manifold,qc1,qc2,qc3\n";
  for (size_t k = 0; k < surface.times.size(); ++k)
    for (const auto elbow : {arms::Elbow::kUp, arms::Elbow::kDown})
      for (size_t j = 0; j < surface.psi.size(); ++j) {
        const size_t i = surface.index(static_cast<int>(k), elbow, static_cast<int>(j));
        if (!surface.feasible[i]) continue;
        const auto& qc = surface.compliances[i];
        csv << surface.times[k] << ',' << arms::to_string(elbow) << ',' << surface.psi[j] << ',' << surface.manifold[i]
            << ',' << qc[0] << ',' << qc[1] << ',' << qc[2] << '\n';
      }
  arms::SurfaceClassOptions class_options;
  class_options.times = class_times;
  const auto classes = arms::surface_classes(m, task, values, class_options);
  // the same count on a grid twice as fine in t and sigma: the count is trusted where they agree
  arms::SurfaceClassOptions fine_options = class_options;
  fine_options.times = 2 * class_options.times + 1;
  fine_options.sigma_uniform = 2 * class_options.sigma_uniform;
  const auto fine = arms::surface_classes(m, task, values, fine_options);
  const bool converged = fine.total_by_elbow == classes.total_by_elbow && fine.cyclic_by_elbow == classes.cyclic_by_elbow;
  const bool cyclic_task = task.cycle_gap() < 1e-9;
  nlohmann::json crossings = nlohmann::json::array();
  for (const auto& c : classes.crossings)
    crossings.push_back({{"t", values[static_cast<size_t>(c.coregular)].t},
                         {"elbow", arms::to_string(values[static_cast<size_t>(c.coregular)].elbow)},
                         {"branch", c.upper ? "above" : "below"},
                         {"psi_c", c.psi_c},
                         {"before", c.from >= 0},
                         {"after", c.to >= 0}});
  nlohmann::json sampled{{"slices", classes.slices},
                         {"runs", classes.runs},
                         {"routes", classes.total},
                         {"routes_elbow_up", classes.total_by_elbow[0]},
                         {"routes_elbow_down", classes.total_by_elbow[1]},
                         {"alignment_crossings", crossings},
                         {"from_start", [&] {
                            nlohmann::json rows = nlohmann::json::array();
                            for (size_t i = 0; i < classes.starts.size(); ++i) {
                              const auto& st = classes.starts[i];
                              nlohmann::json to = nlohmann::json::array();
                              for (size_t e = 0; e < classes.ends.size(); ++e)
                                if (classes.routes[i][e] > 0.0)
                                  to.push_back({{"manifold", classes.ends[e].manifold},
                                                {"sigma", {classes.ends[e].sigma_lower, classes.ends[e].sigma_upper}},
                                                {"routes", classes.routes[i][e]}});
                              rows.push_back({{"elbow", arms::to_string(st.elbow)},
                                              {"manifold", st.manifold},
                                              {"sigma", {st.sigma_lower, st.sigma_upper}},
                                              {"to", to}});
                            }
                            return rows;
                          }()},
                         {"unresolved_crossings", classes.unresolved},
                         {"finer_grid", {{"times", fine_options.times},
                                         {"sigma_uniform", fine_options.sigma_uniform},
                                         {"routes_elbow_up", fine.total_by_elbow[0]},
                                         {"routes_elbow_down", fine.total_by_elbow[1]},
                                         {"cyclic_elbow_up", fine.cyclic_by_elbow[0]},
                                         {"cyclic_elbow_down", fine.cyclic_by_elbow[1]}}},
                         {"converged", converged},
                         {"refined_to_limit", classes.refined_to_limit}};
  if (cyclic_task) {
    sampled["cyclic_routes"] = classes.cyclic;
    sampled["cyclic_routes_elbow_up"] = classes.cyclic_by_elbow[0];
    sampled["cyclic_routes_elbow_down"] = classes.cyclic_by_elbow[1];
  }
  // Sec. 4.4: boundary edges from S, T and C, their ends, and the grid's events beside them
  feasible::BoundaryEdgeOptions edge_options;
  edge_options.planner = config.planner;
  const auto limits = arms::rikc_joint_limit_bifurcations(m, task, values, edge_options);
  const auto points_json = [&](const std::vector<arms::RikcLimitPoint>& points) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& p : points)
      a.push_back({{"t", p.t},
                   {"elbow", arms::to_string(p.elbow)},
                   {"manifold", p.manifold},
                   {"end", feasible::to_string(p.end)},
                   {"edges", p.edges.size()},
                   {"configuration", vector_json(p.q)}});
    return a;
  };
  std::map<std::string, int> ends;
  for (const auto& e : limits.edges) ++ends[feasible::to_string(e.result.end)];
  nlohmann::json grid_events = nlohmann::json::array();
  for (const auto& e : classes.events)
    grid_events.push_back({{"t", e.t}, {"elbow", arms::to_string(e.elbow)}, {"manifold", e.manifold},
                           {"runs", {e.runs_before, e.runs_after}}});
  nlohmann::json edge_list = nlohmann::json::array();
  for (const auto& e : limits.edges) {
    const char* set = e.start.set == arms::BoundaryEdgeStart::Set::kStart      ? "S"
                      : e.start.set == arms::BoundaryEdgeStart::Set::kTerminal ? "T"
                                                                               : "C";
    edge_list.push_back({{"from", set},
                         {"t", e.start.t},
                         {"on", e.start.compliance_self_motion ? "q(psi_c)" : "q(psi)"},
                         {"manifold", e.start.manifold},
                         {"elbow", arms::to_string(e.start.elbow)},
                         {"saturated", config.chain->coordinate_name(e.start.coordinate)},
                         {"upper", e.start.upper},
                         {"forward", e.forward},
                         {"end", feasible::to_string(e.result.end)},
                         {"t_end", e.result.t_end},
                         {"message", e.result.edge.message}});
  }
  nlohmann::json joint_limits{{"boundary_edges", limits.edges.size()},
                              {"skipped_starts", limits.skipped_starts},
                              {"edges", edge_list},
                              {"edge_ends", ends},
                              {"bifurcations", points_json(limits.bifurcations)},
                              {"terminations", points_json(limits.terminations)},
                              {"sampled_surface_events", grid_events}};
  // Sec. 4.5: the bb-roadmap, its routes beside the sampled surface's classes
  const auto roadmap = arms::rikc_roadmap(m, task, values, limits);
  nlohmann::json nodes = nlohmann::json::array(), roadmap_edges = nlohmann::json::array();
  for (const auto& n : roadmap.nodes)
    nodes.push_back({{"label", n.label},
                     {"kind", arms::to_string(n.kind)},
                     {"branch", n.branch},
                     {"t", n.t},
                     {"elbow", arms::to_string(n.elbow)},
                     {"manifold_before", n.before.manifold},
                     {"manifold_after", n.after.manifold}});
  for (const auto& e : roadmap.edges) {
    nlohmann::json via = nlohmann::json::array();
    for (const int c : e.via) via.push_back(roadmap.crossings[static_cast<size_t>(c)].t);
    roadmap_edges.push_back({{"from", roadmap.nodes[static_cast<size_t>(e.from)].label},
                             {"to", roadmap.nodes[static_cast<size_t>(e.to)].label},
                             {"crossings_at", via}});
  }
  const bool agrees = roadmap.total_by_elbow == classes.total_by_elbow && roadmap.cyclic_by_elbow == classes.cyclic_by_elbow;
  nlohmann::json roadmap_json{{"nodes", nodes},
                              {"edges", roadmap_edges},
                              {"coregular_crossings", roadmap.crossings.size()},
                              {"routes", roadmap.total},
                              {"routes_elbow_up", roadmap.total_by_elbow[0]},
                              {"routes_elbow_down", roadmap.total_by_elbow[1]},
                              {"corners", roadmap.corners},
                              {"unresolved_crossings", roadmap.unresolved_crossings},
                              {"inconsistencies", roadmap.inconsistencies},
                              {"agrees_with_sampled_classes", agrees}};
  if (cyclic_task) {
    roadmap_json["cyclic_routes"] = roadmap.cyclic;
    roadmap_json["cyclic_routes_elbow_up"] = roadmap.cyclic_by_elbow[0];
    roadmap_json["cyclic_routes_elbow_down"] = roadmap.cyclic_by_elbow[1];
  }
  nlohmann::json summary{{"roadmap", roadmap_json},
                         {"joint_limits", joint_limits},
                         {"sampled_classes", sampled},
                         {"dexterous_radius", {m.dexterous_inner(), m.dexterous_outer()}},
                         {"coregular_values", coregular},
                         {"coregular_count", values.size()},
                         {"feasible_singularities", feasible},
                         {"start_paths", end_paths_json(m, task, 0.0, config.planner.criterion)},
                         {"end_paths", end_paths_json(m, task, 1.0, config.planner.criterion)},
                         {"surface", {{"times", times}, {"psi_samples", psi_samples}}}};
  add_provenance(summary, config, config_path);
  write_outputs(out_dir, summary,
                {{"surface.csv", csv.str()}, {"alignments.csv", alignments.str()}, {"roadmap.dot", arms::to_dot(roadmap)}});
  std::fprintf(stderr, "bbplan: %zu coregular values (%d with a feasible singularity); bb-roadmap: %zu nodes, %.0f routes (elbow up "
               "%.0f, down %.0f)%s%s; the sampled surface's classes: %.0f routes "
               "(elbow up %.0f, down %.0f)%s -> %s\n", values.size(), feasible, roadmap.nodes.size(), roadmap.total,
               roadmap.total_by_elbow[0], roadmap.total_by_elbow[1], agrees ? ", the sampled classes" : ", NOT the sampled classes",
               roadmap.inconsistencies.empty() ? "" : " (with inconsistencies: summary.json)", classes.total,
               classes.total_by_elbow[0], classes.total_by_elbow[1],
               classes.unresolved      ? ", some alignment crossings unresolved (sample finer)"
               : !converged            ? ", NOT the count of a grid twice as fine (sample finer: --class-times)"
                                       : ", the same on a grid twice as fine",
               out_dir.c_str());
  return 0;
}

}  // namespace bb::app
