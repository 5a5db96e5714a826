#include "cli_common.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "io/option_registry.hpp"

namespace bb::app {

JointVector parse_configuration(const std::string& text, const rikc::PlanarChain& chain, const std::string& option) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  // "1,2,3," once passed as three numbers (getline drops the empty last item)
  if (text.empty() || text.back() == ',') throw InvalidInput(option + ": an empty coordinate in '" + text + "'");
  while (std::getline(ss, item, ',')) {
    double v = 0.0;
    try {
      v = io::evaluate_expression(item);
    } catch (const std::exception&) {
      throw InvalidInput(option + ": '" + item + "' is not a number");
    }
    if (!std::isfinite(v)) throw InvalidInput(option + ": '" + item + "' is not a finite number");
    values.push_back(v);
  }
  const int n = chain.joint_coordinates();
  if (static_cast<int>(values.size()) != n)
    throw InvalidInput(option + ": expected " + std::to_string(n) + " comma-separated coordinates (" +
                       chain.coordinate_name(0) + ", ..., " + chain.coordinate_name(n - 1) + "), got " +
                       std::to_string(values.size()));
  JointVector q(n);
  for (int i = 0; i < n; ++i) q[i] = values[static_cast<size_t>(i)];
  return q;
}

std::pair<double, JointVector> parse_timed_configuration(const std::string& text, const rikc::PlanarChain& chain,
                                                         const std::string& option) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw InvalidInput(option + ": expected t:q1,q2,..., got '" + text + "'");
  double t;
  try {
    t = io::evaluate_expression(text.substr(0, colon));
  } catch (const std::exception&) {
    throw InvalidInput(option + ": '" + text.substr(0, colon) + "' is not a time");
  }
  if (!(t >= 0.0 && t <= 1.0)) throw InvalidInput(option + ": the time " + text.substr(0, colon) + " is outside [0, 1]");
  return {t, parse_configuration(text.substr(colon + 1), chain, option)};
}

namespace {
std::vector<std::string>& command_line_words() {
  static std::vector<std::string> words;
  return words;
}
}  // namespace

void set_command_line(int argc, char** argv) {
  command_line_words().assign(argv, argv + argc);
}

void check_output_folder(const std::string& dir) { io::check_run_folder(dir); }

void write_outputs(const std::filesystem::path& dir, nlohmann::json summary,
                   const std::vector<std::pair<std::string, std::string>>& files) {
  nlohmann::json names = nlohmann::json::array();
  for (const auto& [name, content] : files) names.push_back(name);
  summary["files"] = names;  // the files of this run, written before the summary
  io::check_finite(summary);
  auto all = files;
  all.emplace_back("summary.json", summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  io::write_run_folder(dir, all);  // the whole run replaces the folder's content at once
}

void add_provenance(nlohmann::json& summary, const io::Config& config, const std::string& config_path) {
  summary["version"] = io::version();
  summary["git_revision"] = io::git_revision();
  summary["command_line"] = command_line_words();
  summary["config_file"] = config_path;
  summary["config"] = io::yaml_to_json(config.raw);
  summary["options"] = io::resolved_options(config);  // every option as the run resolved it, defaults included
}

}  // namespace bb::app
