#pragma once
// The outputs of the global planners as the CLI writes them: summary.json of a bb-roadmap, a solve
// and the two baselines, and the node paths of a roadmap as CSV. (Provenance is added by the caller.)
#include <nlohmann/json.hpp>
#include <string>

#include "global/dynamic_programming.hpp"
#include "global/multistart.hpp"
#include "global/solver.hpp"
#include "roadmap/roadmap_builder.hpp"

namespace bb::io {

/// Coregular times and conditions, sub-tasks (labels, W-sheets, classes per start node), nodes,
/// edges and the class counts by (3.4) and by traversal.
[[nodiscard]] nlohmann::json roadmap_summary(const roadmap::BifurcationModel& model, const roadmap::Roadmap& roadmap,
                                             rikc::PathBoundary boundary, double time_shift);
/// One row per sample (200 per path) of every node's self-motion path: layer, branch, t, psi, q.
[[nodiscard]] std::string node_paths_csv(const rikc::PlanarChain& chain, const roadmap::Roadmap& roadmap);
/// Best cost and route, class counts, bounds and certificates, local optima, sub-task reports and
/// seconds per step; infinite values (no path, no bound) as null.
[[nodiscard]] nlohmann::json solve_summary(const global::SolveResult& result, const global::SolveOptions& options,
                                           rikc::PathBoundary boundary);

/// Best cost and route, distinct optima, every seed's cost, counts, the stop and seconds.
[[nodiscard]] nlohmann::json multistart_summary(const global::MultistartResult& result);
/// Grid and deformed costs (null when there is none), the route, states, the grid and seconds.
[[nodiscard]] nlohmann::json dp_summary(const global::DpResult& result, const global::DpOptions& dp);

}  // namespace bb::io
