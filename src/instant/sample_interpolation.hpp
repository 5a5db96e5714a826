#pragma once
// q(t) between the samples of a joint path, the one interpolation every module that reads sampled
// paths shares (deformation's discretisation, the bb-algorithm's joins and comparisons).
#include <vector>

#include "instant/instantaneous_planner.hpp"

namespace bb::instant {

/// q(t) by linear interpolation of samples in increasing t, clamped to their time span. The
/// samples must not be empty.
[[nodiscard]] JointVector interpolate(const std::vector<PathSample>& path, double t);

}  // namespace bb::instant
