#pragma once
// A benchmark sweep (docs/sweeps.md): experiment configs (`base`, or a generated task family),
// config keys varied over lists (`axes`, a product; `zip` groups vary together), the commands run
// on every point (`methods`, each with its own flags and config overrides) and `repeats` for timing.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sweep/task_family.hpp"

namespace bb::sweep {

/// One command run on every point: `solve`, `multistart`, `dp` or `instantaneous`, with its
/// command-line flags (from `seeds`, `time_budget`, `threads`) and config overrides (keys with a
/// dot, `bb.bound_window: 3`).
struct MethodSpec {
  std::string command;
  std::vector<std::pair<std::string, std::string>> flags;      ///< ("--seeds", "8"), in a fixed order
  std::vector<std::pair<std::string, YAML::Node>> overrides;   ///< config key path, value
  std::string label;                                           ///< "multistart(seeds=8)": the results' method column
  std::optional<double> time_budget;                           ///< seconds (the run's --time-budget)
};

/// A config key path varied over `values`; axes sharing a zip group vary together.
struct Axis {
  std::string key;
  std::vector<YAML::Node> values;
  int zip_group = -1;  ///< -1: its own factor of the product
};

struct SweepSpec {
  std::filesystem::path source;                   ///< the sweep file
  std::vector<std::filesystem::path> bases;       ///< experiment configs (absolute)
  std::optional<TaskFamilySpec> tasks;            ///< generated tasks (in place of or besides the bases)
  std::vector<Axis> axes;
  std::vector<MethodSpec> methods;
  int repeats = 1;
  /// A run still going this long after its time budget (or at all, without one) is killed and
  /// recorded as `timeout`.
  double grace_seconds = 60.0;
  std::optional<double> run_timeout;              ///< seconds: a hard limit for runs without a budget
};

/// Reads and checks a sweep file. Throws bb::InvalidInput naming the offending key (`axes.bb.xi`,
/// `methods[2]`) for anything malformed; a base path is relative to the sweep file.
[[nodiscard]] SweepSpec load_sweep(const std::filesystem::path& path);

/// Sets `value` at the key path `key` ("task.motion.start", "task.motion.waypoints[2]") of a config,
/// creating missing mappings. Throws bb::InvalidInput naming the key where a path runs through a
/// value that is not a mapping or a list.
void set_key(YAML::Node& config, const std::string& key, const YAML::Node& value);

}  // namespace bb::sweep
