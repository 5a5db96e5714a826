#include "rikc/end_conditions.hpp"

namespace bb::rikc {

const char* to_string(PathBoundary boundary) {
  switch (boundary) {
    case PathBoundary::kFree: return "free";
    case PathBoundary::kFixed: return "fixed";
    case PathBoundary::kPeriodic: return "periodic";
    case PathBoundary::kFixedStart: return "fixed_start";
    case PathBoundary::kFixedEnd: return "fixed_end";
  }
  return "?";
}

bool holds_end(PathBoundary boundary, int end) {
  return boundary == PathBoundary::kFixed || (end == 0 && boundary == PathBoundary::kFixedStart) ||
         (end == 1 && boundary == PathBoundary::kFixedEnd);
}

}  // namespace bb::rikc
