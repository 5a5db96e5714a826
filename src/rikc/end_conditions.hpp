#pragma once
// The boundary conditions of a joint path (Sec. 3.2.2): free ends, fixed ends (3.2) or periodic
// ends (3.3), and the fixed configurations they hold.
#include <optional>

#include "rikc/types.hpp"

namespace bb::rikc {

enum class PathBoundary { kFree, kFixed, kPeriodic, kFixedStart, kFixedEnd };
[[nodiscard]] const char* to_string(PathBoundary boundary);
/// Whether the boundary holds the first (end = 0) or the last (end = 1) configuration of a path.
[[nodiscard]] bool holds_end(PathBoundary boundary, int end);

struct EndConditions {
  PathBoundary boundary = PathBoundary::kFree;
  /// The fixed configurations at t = 0 and t = 1, given where `boundary` holds that end and only then.
  std::optional<JointVector> start, end;
};

}  // namespace bb::rikc
