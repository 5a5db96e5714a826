// bbplan: the command line. Every bad input ends with one line "bbplan: error: ..." naming the
// offending key or value, and exit code 2.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "instant/instantaneous_planner.hpp"
#include "instant/start_projection.hpp"
#include "io/config.hpp"
#include "io/output.hpp"
#include "rikc/actuator_map.hpp"
#include "rikc/forward_map.hpp"

namespace {

using nlohmann::json;

template <typename M>
json matrix_json(const M& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

template <typename V>
json vector_json(const V& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

std::vector<double> parse_list(const std::string& text, const std::string& option) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      out.push_back(bb::io::evaluate_expression(item));
    } catch (const std::exception&) {
      throw bb::InvalidInput(option + ": '" + item + "' is not a number");
    }
  }
  return out;
}

int run_instantaneous(const std::string& config_path, const std::string& out_dir) {
  const auto t0 = std::chrono::steady_clock::now();
  const bb::io::Config config = bb::io::load_config(config_path);
  if (!config.start) throw bb::io::ConfigError("start: required key is missing (the start configuration)");
  const auto projection = bb::instant::project_onto_task(*config.chain, *config.task, config.planner.t_start,
                                                         *config.start, config.projection);
  bb::instant::InstantaneousPlanner planner(*config.chain, *config.task, config.planner);
  const auto result = planner.plan(projection.q);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  json summary = bb::io::instantaneous_summary(*config.chain, result, projection);
  summary["seconds"] = seconds;
  summary["config_file"] = config_path;
  summary["planner"] = bb::io::planner_options_json(*config.chain, config.planner);
  summary["config"] = bb::io::yaml_to_json(config.raw);
  bb::io::check_finite(summary);
  const std::string csv = bb::io::path_csv(*config.chain, config.task->space(), result);
  bb::io::write_file_atomically(std::filesystem::path(out_dir) / "path.csv", csv);
  bb::io::write_file_atomically(std::filesystem::path(out_dir) / "summary.json", summary.dump(2) + "\n");
  std::fprintf(stderr, "bbplan: %s at t = %.6g (%s), cost %.6g, max task error %.2e, %zu events, %.3f s -> %s\n",
               summary["status"].get<std::string>().c_str(), result.t_end, result.message.c_str(), result.cost,
               result.max_task_error, result.events.size(), seconds, out_dir.c_str());
  return 0;
}

int run_eval(const std::string& config_path, const std::string& q_text, const std::optional<double>& t) {
  const bb::io::Config config = bb::io::load_config(config_path);
  const auto& chain = *config.chain;
  const auto& task = *config.task;
  const auto values = parse_list(q_text, "--q");
  if (static_cast<int>(values.size()) != chain.joint_coordinates())
    throw bb::InvalidInput("--q: expected " + std::to_string(chain.joint_coordinates()) + " comma-separated coordinates (" +
                           chain.coordinate_name(0) + ", ..., " + chain.coordinate_name(chain.joint_coordinates() - 1) +
                           "), got " + std::to_string(values.size()));
  bb::JointVector q(chain.joint_coordinates());
  for (int i = 0; i < q.size(); ++i) q[i] = values[static_cast<size_t>(i)];
  bb::TaskVector x;
  bb::TaskJacobian J;
  bb::rikc::forward_map(chain, task.space(), q, x, &J);
  bb::JointVector phi;
  bb::JointMatrix J_phi, W;
  bb::rikc::actuator_map(chain, q, phi);
  bb::rikc::actuator_jacobian(chain, q, J_phi);
  bb::rikc::weighting_matrix(chain, config.planner.criterion, q, W);
  json out{{"f", vector_json(x)}, {"J", matrix_json(J)}, {"h", vector_json(phi)}, {"J_phi", matrix_json(J_phi)},
           {"W", matrix_json(W)}};
  if (t) {
    if (*t < 0.0 || *t > 1.0) throw bb::InvalidInput("--t: expected a time in [0, 1], got " + std::to_string(*t));
    bb::TaskVector xt, xdot;
    task.evaluate(*t, xt, &xdot);
    out["t"] = *t;
    out["x"] = vector_json(xt);
    out["xdot"] = vector_json(xdot);
  }
  bb::io::check_finite(out);
  std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bbplan: global path planning of redundant serial manipulators with passive compliance control"};
  app.require_subcommand(1);
  app.set_version_flag("--version", bb::io::version());

  std::string config_path, out_dir, q_text;
  std::optional<double> t;
  auto* inst = app.add_subcommand("instantaneous", "instantaneous resolution (Ch. 2) of the config's task");
  inst->add_option("config", config_path, "YAML config (docs/config.md)")->required();
  inst->add_option("--out", out_dir, "output folder for summary.json and path.csv")->required();
  auto* eval = app.add_subcommand("eval", "the maps f, J, h, J_phi, W at one configuration, as JSON");
  eval->add_option("config", config_path, "YAML config (docs/config.md)")->required();
  eval->add_option("--q", q_text, "joint configuration: comma-separated angles (rad) then compliances")->required();
  eval->add_option("--t", t, "also the task x(t) and xdot(t) at this time");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*inst) return run_instantaneous(config_path, out_dir);
    if (*eval) return run_eval(config_path, q_text, t);
  } catch (const bb::InvalidInput& e) {
    std::fprintf(stderr, "bbplan: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bbplan: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
