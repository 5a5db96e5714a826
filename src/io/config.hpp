#pragma once
// The YAML config of a run (docs/config.md): robot, task, start configuration and planner options.
// It maps onto the parameter structs of the modules; their in-class defaults are the defaults.
#include <optional>
#include <string>

#include "global/solver.hpp"
#include "global/dynamic_programming.hpp"
#include "global/multistart.hpp"
#include "deform/path_deformer.hpp"
#include "instant/instantaneous_planner.hpp"
#include "instant/start_projection.hpp"
#include "io/config_node.hpp"
#include "rikc/planar_chain.hpp"
#include "rikc/problem.hpp"
#include "rikc/task_manipulation_path.hpp"

namespace bb::io {

struct Config {
  std::string source;  ///< file name, for messages
  std::optional<rikc::PlanarChain> chain;
  std::optional<rikc::TaskManipulationPath> task;
  std::optional<JointVector> start;  ///< the given start configuration (before projection)
  instant::ProjectionOptions projection;
  std::optional<JointVector> end;    ///< the `end` section: a fixed end configuration (before projection)
  instant::ProjectionOptions end_projection;
  instant::InstantaneousOptions planner;
  deform::DeformOptions deform;  ///< the `deform` section (criterion from planner.criterion)
  global::SolveOptions bb;          ///< the `bb` section; bb.deform is `deform`
  global::MultistartOptions multistart;
  global::DpOptions dp;
  YAML::Node raw;  ///< the parsed document, echoed into outputs
};

/// Parses and validates a whole config; throws ConfigError / bb::InvalidInput with the key path.
[[nodiscard]] Config parse_config(const YAML::Node& root, const std::string& source);
/// The planning problem of a config: robot, task, planner.criterion, and the end conditions of
/// deform.boundary with the fixed configurations it asks for (`start` projected onto the task at
/// t = 0, `end` at t = 1). Throws ConfigError when one is missing.
[[nodiscard]] rikc::Problem make_problem(const Config& config);
/// Reads a file; a missing file or a YAML syntax error is a ConfigError naming the file and line.
[[nodiscard]] Config load_config(const std::string& path);

// The pieces, for reuse by later commands.
[[nodiscard]] rikc::PlanarChain parse_robot(const ConfigNode& node);
[[nodiscard]] rikc::TaskManipulationPath parse_task(const ConfigNode& node);
[[nodiscard]] rikc::ScalarProfile parse_profile(const ConfigNode& node);
[[nodiscard]] ComplianceMatrix parse_compliance_matrix(const ConfigNode& node, int mp);
[[nodiscard]] JointVector parse_start(const ConfigNode& node, const rikc::PlanarChain& chain);
[[nodiscard]] instant::InstantaneousOptions parse_planner(const ConfigNode& node, const rikc::PlanarChain& chain);
[[nodiscard]] deform::DeformOptions parse_deform(const ConfigNode& node);
[[nodiscard]] global::SolveOptions parse_bb(const ConfigNode& node);
[[nodiscard]] global::MultistartOptions parse_multistart(const ConfigNode& node);
[[nodiscard]] global::DpOptions parse_dp(const ConfigNode& node);

/// A joint path written by bbplan (path.csv: a column t and one per joint coordinate, by name);
/// throws ConfigError naming the file and the row of a bad value.
[[nodiscard]] std::vector<instant::PathSample> read_path_csv(const std::string& path, const rikc::PlanarChain& chain);

}  // namespace bb::io
