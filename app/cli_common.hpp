#pragma once
// Helpers shared by the bbplan commands: JSON of Eigen values, parsing of configurations given on
// the command line, and the atomic writing of a command's outputs.
#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/config.hpp"
#include "io/output.hpp"

namespace bb::app {

template <typename M>
nlohmann::json matrix_json(const M& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

template <typename V>
nlohmann::json vector_json(const V& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

/// "q1,q2,..." (numbers or expressions in pi) as a joint configuration of the chain; the message
/// names `option` and the expected coordinates.
JointVector parse_configuration(const std::string& text, const rikc::PlanarChain& chain, const std::string& option);

/// "t:q1,q2,..." as a time in [0, 1] and a joint configuration.
std::pair<double, JointVector> parse_timed_configuration(const std::string& text, const rikc::PlanarChain& chain,
                                                         const std::string& option);

/// --out before any computing: io::check_run_folder (a new, empty or earlier run's folder that
/// can be written into, else bb::InvalidInput naming it).
void check_output_folder(const std::string& dir);
/// Checks `summary` for non-finite numbers, then writes it and the other files as one run into
/// `dir` (io::write_run_folder: the earlier run's files are replaced at once, never mixed).
void write_outputs(const std::filesystem::path& dir, nlohmann::json summary,
                   const std::vector<std::pair<std::string, std::string>>& files);

/// The command line, for the provenance of every output (main sets it first).
void set_command_line(int argc, char** argv);

/// Fields every summary.json carries: version, git revision, command line, config file, the config
/// as read and every option as resolved (defaults included).
void add_provenance(nlohmann::json& summary, const io::Config& config, const std::string& config_path);

}  // namespace bb::app
