#pragma once
// Output files: written atomically (a temporary file in the same folder, then a rename) so that an
// interrupted run leaves no half-written result, and checked so that no NaN or infinity is written.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>
#include <string>
#include <utility>
#include <vector>

#include "instant/instantaneous_planner.hpp"
#include "instant/start_projection.hpp"
#include "rikc/planar_chain.hpp"

namespace bb::io {

/// The toolkit's version, recorded in every output file.
[[nodiscard]] const char* version();
/// The git revision the build was configured from (`git describe --always --dirty`; "unknown"
/// outside a git checkout), recorded in every summary.
[[nodiscard]] const char* git_revision();

/// Writes `content` to `path` through a temporary file and a rename; creates missing folders.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

/// A run folder (every command's --out): empty, new, or holding one earlier run's files (its
/// summary.json and the files that summary lists). Creates it when missing; throws bb::InvalidInput
/// naming the folder when it is a file, cannot be created or written, or holds anything else (a
/// file of another run's or the user's is never overwritten or removed). Removes what killed runs
/// into it left (hidden staging folders beside it whose process is gone).
void check_run_folder(const std::filesystem::path& dir);

/// Writes one run's files into `dir` as a unit: all of them into a hidden staging folder beside it
/// (`.NAME.bbplan-stage-PID`), which is then exchanged with `dir` in one atomic rename
/// (renameat2 RENAME_EXCHANGE) and the earlier content removed. A reader of `dir` sees the earlier
/// run's complete files or this run's, never a mix; a kill leaves at most the staging folder, which
/// the next check_run_folder removes. `dir` must have passed check_run_folder.
void write_run_folder(const std::filesystem::path& dir, const std::vector<std::pair<std::string, std::string>>& files);

/// Throws bb::InvalidInput naming the first non-finite number in `value` (by its JSON path).
void check_finite(const nlohmann::json& value, const std::string& where = "");

/// The joint path as CSV: t, the joint coordinates q, the actuator coordinates phi = h(q), the
/// realised task f(q) (columns f_x, f_y[, f_psi], f_C11, ...), cond(J) and G_inst.
[[nodiscard]] std::string path_csv(const rikc::PlanarChain& chain, const rikc::TaskSpace& space,
                                   const std::vector<instant::PathSample>& samples);

/// summary.json of an instantaneous run (status, t_end, max_task_error, cost, events, ...).
[[nodiscard]] nlohmann::json instantaneous_summary(const rikc::PlanarChain& chain,
                                                   const instant::InstantaneousResult& result,
                                                   const instant::StartProjection& projection);

/// Every planner option, resolved (defaults included), as recorded in summary.json.
[[nodiscard]] nlohmann::json planner_options_json(const rikc::PlanarChain& chain,
                                                  const instant::InstantaneousOptions& options);

/// A YAML document as JSON (scalars that read as numbers become numbers), to echo parameters.
[[nodiscard]] nlohmann::json yaml_to_json(const YAML::Node& node);

}  // namespace bb::io
