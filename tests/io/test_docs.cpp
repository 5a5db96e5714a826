// docs/config.md is checked against the code: every YAML example in it is a complete config that
// parses, and its table of planner defaults is the code's InstantaneousOptions{}.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "io/config.hpp"
#include "io/output.hpp"
#include "rikc/thesis_models.hpp"

namespace bb::io {
namespace {

std::string read_docs() {
  std::ifstream in(std::string(BBPLAN_SOURCE_DIR) + "/docs/config.md");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Docs, EveryYamlExampleInConfigMdParses) {
  const std::string docs = read_docs();
  ASSERT_FALSE(docs.empty());
  const std::regex block("```yaml\n([\\s\\S]*?)```");
  int count = 0;
  for (auto it = std::sregex_iterator(docs.begin(), docs.end(), block); it != std::sregex_iterator(); ++it) {
    const std::string yaml = (*it)[1];
    EXPECT_NO_THROW((void)parse_config(YAML::Load(yaml), "docs/config.md example " + std::to_string(count)))
        << yaml;
    ++count;
  }
  EXPECT_GE(count, 4);
}

TEST(Docs, PlannerDefaultsTableMatchesTheCode) {
  const std::string docs = read_docs();
  const auto section = docs.find("## `planner`");
  ASSERT_NE(section, std::string::npos);
  const std::string table = docs.substr(section, docs.find("\n## ", section + 1) - section);
  const rikc::PlanarChain chain = rikc::three_r_vsa(false);
  const nlohmann::json defaults = planner_options_json(chain, instant::InstantaneousOptions{});
  const std::regex row("\\| `(\\w+)` \\| `?([^|`]+?)`? \\|");
  int checked = 0;
  for (auto it = std::sregex_iterator(table.begin(), table.end(), row); it != std::sregex_iterator(); ++it) {
    const std::string key = (*it)[1], value = (*it)[2];
    ASSERT_TRUE(defaults.contains(key)) << "docs/config.md lists an unknown planner key " << key;
    const auto& d = defaults[key];
    if (d.is_number()) {
      EXPECT_DOUBLE_EQ(std::stod(value), d.get<double>()) << key;
    } else if (d.is_string()) {
      EXPECT_EQ(value, d.get<std::string>()) << key;
    } else {
      EXPECT_EQ(value, d.dump()) << key;
    }
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(defaults.size())) << "every planner option is documented";
}

TEST(Docs, DeformDefaultsTableMatchesTheCode) {
  const std::string docs = read_docs();
  const auto section = docs.find("## `deform`");
  ASSERT_NE(section, std::string::npos);
  const std::string table = docs.substr(section, docs.find("\n## ", section + 1) - section);
  const deform::DeformOptions d;
  const nlohmann::json defaults{{"boundary", deform::to_string(d.boundary)},
                                {"nodes", d.nodes},
                                {"required_times", nlohmann::json::array()},
                                {"arc_half_width", d.arc_half_width},
                                {"task_error_threshold", d.task_error_threshold},
                                {"max_refinements", d.max_refinements},
                                {"max_recentrings", d.max_recentrings},
                                {"optimizer", deform::to_string(d.optimizer)},
                                {"tolerance", d.ipopt.tolerance},
                                {"max_iterations", d.ipopt.max_iterations},
                                {"exact_hessian", d.ipopt.exact_hessian}};
  const std::regex row("\\| `(\\w+)` \\| `?([^|`]+?)`? \\|");
  int checked = 0;
  for (auto it = std::sregex_iterator(table.begin(), table.end(), row); it != std::sregex_iterator(); ++it) {
    const std::string key = (*it)[1], value = (*it)[2];
    ASSERT_TRUE(defaults.contains(key)) << "docs/config.md lists an unknown deform key " << key;
    if (defaults[key].is_number()) EXPECT_DOUBLE_EQ(std::stod(value), defaults[key].get<double>()) << key;
    else if (defaults[key].is_string()) EXPECT_EQ(value, defaults[key].get<std::string>()) << key;
    else if (defaults[key].is_boolean()) EXPECT_EQ(value, defaults[key].get<bool>() ? "true" : "false") << key;
    else EXPECT_EQ(value, defaults[key].dump()) << key;
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(defaults.size()));
  // and the config keys are exactly these
  YAML::Node n = YAML::Load("{boundary: fixed, nodes: 9, arc_half_width: 0.5, task_error_threshold: 1e-8, max_refinements: 1, "
                            "max_recentrings: 2, optimizer: nlopt_lbfgs, tolerance: 1e-7, max_iterations: 50}");
  const deform::DeformOptions parsed = parse_deform(ConfigNode(n, "deform"));
  EXPECT_EQ(parsed.nodes, 9);
  EXPECT_EQ(parsed.optimizer, deform::Optimizer::kNloptLbfgs);
}

TEST(Docs, BbDefaultsTableMatchesTheCode) {
  const std::string docs = read_docs();
  const auto section = docs.find("## `bb`");
  ASSERT_NE(section, std::string::npos);
  const std::string table = docs.substr(section, docs.find("\n## ", section + 1) - section);
  const global::SolveOptions o;
  const nlohmann::json defaults{{"samples_per_node", o.subtask.samples_per_node},
                                {"bound_offset", o.subtask.bound_offset},
                                {"seeds_per_class", o.subtask.seeds_per_class},
                                {"subtask_nodes", o.subtask.nodes},
                                {"complete_nodes_per_subtask", o.complete_nodes_per_subtask},
                                {"initial_paths_per_class", o.initial_paths_per_class},
                                {"retry_initial_paths", o.retry_initial_paths},
                                {"prime_upper_bound", o.prime_upper_bound},
                                {"bound_window", o.bound_window},
                                {"cull", o.cull},
                                {"time_budget", "none"},
                                {"max_deformed_classes", o.max_deformed_classes},
                                {"roadmap_seeds", o.roadmap.search.seeds},
                                {"progress_interval", o.progress_interval}};
  EXPECT_FALSE(std::isfinite(o.time_budget));  // "none"
  const std::regex row("\\| `(\\w+)` \\| `?([^|`]+?)`? \\|");
  int checked = 0;
  std::string yaml = "{";
  for (auto it = std::sregex_iterator(table.begin(), table.end(), row); it != std::sregex_iterator(); ++it) {
    const std::string key = (*it)[1], value = (*it)[2];
    ASSERT_TRUE(defaults.contains(key)) << "docs/config.md lists an unknown bb key " << key;
    const auto& d = defaults[key];
    if (d.is_number()) EXPECT_DOUBLE_EQ(std::stod(value), d.get<double>()) << key;
    else if (d.is_boolean()) EXPECT_EQ(value, d.get<bool>() ? "true" : "false") << key;
    else EXPECT_EQ(value, d.get<std::string>()) << key;
    if (key != "time_budget") yaml += (checked ? ", " : "") + key + ": " + value;
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(defaults.size()));
  // every documented key is accepted by the parser, with the documented defaults
  const global::SolveOptions parsed = parse_bb(ConfigNode(YAML::Load(yaml + "}"), "bb"));
  EXPECT_EQ(parsed.subtask.nodes, o.subtask.nodes);
  EXPECT_EQ(parsed.prime_upper_bound, o.prime_upper_bound);
  EXPECT_EQ(parsed.bound_window, o.bound_window);
  EXPECT_EQ(parsed.complete_nodes_per_subtask, o.complete_nodes_per_subtask);
}

}  // namespace
}  // namespace bb::io
