#pragma once
// JSON and CSV of self-motion paths, shared by the selfmotion, surface and boundary commands.
#include <nlohmann/json.hpp>
#include <string>

#include "rikc/planar_chain.hpp"
#include "rikc/task_space.hpp"
#include "selfmotion/self_motion_path.hpp"

namespace bb::app {

nlohmann::json stop_json(const rikc::PlanarChain& chain, const selfmotion::SelfMotionStop& stop);
/// closed, length, bounds, stops, samples, and the largest task error over the samples and the
/// midpoints between them (the spline's own error).
nlohmann::json self_motion_json(const rikc::PlanarChain& chain, const rikc::TaskSpace& space, const TaskVector& x,
                                const selfmotion::SelfMotionPath& path);
/// Rows psi, q at the stored samples.
std::string self_motion_csv(const rikc::PlanarChain& chain, const selfmotion::SelfMotionPath& path);

}  // namespace bb::app
