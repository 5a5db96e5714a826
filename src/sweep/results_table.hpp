#pragma once
// A sweep's results: one record per finished run (runs/ID/record.json) and results.csv, one row per
// finished run in the sweep's order: id, status, error, method, task, crossings, repeat, one column
// per axis (named by its key path), best_cost, seconds, then every scalar of the run's summary.json
// (nested keys joined by dots; the config echo left out, it is runs/ID/config.yaml).
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "sweep/sweep_plan.hpp"

namespace bb::sweep {

/// How a run ended: ok (exit 0), failed (bad config point, solver failure, crash: `error` holds the
/// last line of its stderr), timeout (its budget stopped it without a result, or the sweep killed it).
struct RunRecord {
  std::string status;
  std::string error;
  double seconds = 0.0;
  int exit_code = 0;
  nlohmann::json summary;  ///< the run's summary.json (null when it wrote none)
};

/// The record as runs/ID/record.json holds it (with the run's id, method, task and axis values).
[[nodiscard]] nlohmann::json record_json(const Run& run, const RunRecord& record);

/// results.csv of the runs that have a record (records[i] for runs[i], nullopt: not finished).
[[nodiscard]] std::string results_csv(const std::vector<Run>& runs, const std::vector<std::optional<nlohmann::json>>& records,
                                      const std::vector<std::string>& axis_keys);

}  // namespace bb::sweep
