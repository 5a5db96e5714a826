#include "instant/sample_interpolation.hpp"

#include <algorithm>

namespace bb::instant {

JointVector interpolate(const std::vector<PathSample>& path, double t) {
  if (t <= path.front().t) return path.front().q;
  if (t >= path.back().t) return path.back().q;
  const auto it = std::lower_bound(path.begin(), path.end(), t, [](const PathSample& s, double v) { return s.t < v; });
  const size_t i = static_cast<size_t>(it - path.begin());
  const double a = (t - path[i - 1].t) / (path[i].t - path[i - 1].t);
  return (1 - a) * path[i - 1].q + a * path[i].q;
}

}  // namespace bb::instant
