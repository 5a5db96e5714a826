#pragma once
// A sweep expanded into its runs: every (task, axis point, method, repeat), each with its resolved
// config and an id that is a hash of that config and the method, so that a rerun of the same sweep
// finds the runs it already completed.
#include <string>
#include <utility>
#include <vector>

#include "sweep/sweep_spec.hpp"

namespace bb::sweep {

struct Run {
  std::string id;                 ///< 16 hex digits: FNV-1a of the config text, the method and the repeat
  std::string task;               ///< the base config's file name or the generated task's name
  int crossings = -1;             ///< a generated task's K (-1 for a base)
  std::vector<std::pair<std::string, std::string>> axis_values;  ///< key, value as YAML text
  const MethodSpec* method = nullptr;
  int repeat = 0;
  std::string config_yaml;        ///< the resolved config, as written to runs/ID/config.yaml
};

/// Every run of the sweep in a fixed order: tasks (bases, then generated), axis points (the product,
/// first axis slowest), methods, repeats. Throws bb::InvalidInput for a base that is not YAML or a
/// key path that cannot be set (naming the axis).
[[nodiscard]] std::vector<Run> plan_runs(const SweepSpec& spec);

/// FNV-1a 64 as 16 hex digits.
[[nodiscard]] std::string hash_hex(const std::string& text);

}  // namespace bb::sweep
