#include "self_motion_output.hpp"

#include <sstream>

#include "rikc/forward_map.hpp"

namespace bb::app {

nlohmann::json stop_json(const rikc::PlanarChain& chain, const selfmotion::SelfMotionStop& stop) {
  nlohmann::json j{{"reason", selfmotion::to_string(stop.reason)}, {"psi", stop.psi}};
  if (stop.reason == selfmotion::StopReason::kLimit) {
    j["coordinate"] = chain.coordinate_name(stop.coordinate);
    j["limit"] = stop.upper ? "upper" : "lower";
  }
  if (stop.reason == selfmotion::StopReason::kSingularity) j["relative_smallest_singular"] = stop.smallest_singular;
  return j;
}

nlohmann::json self_motion_json(const rikc::PlanarChain& chain, const rikc::TaskSpace& space, const TaskVector& x,
                                const selfmotion::SelfMotionPath& path) {
  double max_error = 0.0, max_spline_error = 0.0;
  TaskVector f, e;
  const auto psi = path.arc_lengths();
  const auto qs = path.configurations();
  for (size_t i = 0; i < psi.size(); ++i) {
    rikc::forward_map(chain, space, qs[i], f);
    rikc::task_difference(space, f, x, e);
    max_error = std::max(max_error, e.norm());
    if (i + 1 < psi.size()) {
      rikc::forward_map(chain, space, path.configuration(0.5 * (psi[i] + psi[i + 1])), f);
      rikc::task_difference(space, f, x, e);
      max_spline_error = std::max(max_spline_error, e.norm());
    }
  }
  return {{"closed", path.closed()},
          {"length", path.length()},
          {"psi_min", path.lower_bound()},
          {"psi_max", path.upper_bound()},
          {"stops", {{"backward", stop_json(chain, path.lower_stop())}, {"forward", stop_json(chain, path.upper_stop())}}},
          {"samples", psi.size()},
          {"max_task_error", max_error},
          {"max_spline_task_error", max_spline_error}};
}

std::string self_motion_csv(const rikc::PlanarChain& chain, const selfmotion::SelfMotionPath& path) {
  std::ostringstream out;
  out.precision(17);
  out << "psi";
  for (int i = 0; i < chain.joint_coordinates(); ++i) out << ',' << chain.coordinate_name(i);
  out << '\n';
  const auto psi = path.arc_lengths();
  const auto qs = path.configurations();
  for (size_t k = 0; k < psi.size(); ++k) {
    out << psi[k];
    for (int i = 0; i < chain.joint_coordinates(); ++i) out << ',' << qs[k][i];
    out << '\n';
  }
  return out.str();
}

}  // namespace bb::app
