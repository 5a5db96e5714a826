#include "rikc/planar_chain.hpp"

#include <cmath>
#include <numeric>

namespace bb::rikc {
namespace {
std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
}  // namespace

PlanarChain::PlanarChain(Parameters parameters) : params_(std::move(parameters)) {
  const auto np = params_.link_lengths.size();
  if (np < 2 || np > static_cast<size_t>(kMaxKinematicJoints))
    throw InvalidInput("robot.links: expected 2 to " + std::to_string(kMaxKinematicJoints) +
                       " link lengths, got " + std::to_string(np));
  for (size_t i = 0; i < np; ++i)
    if (!(params_.link_lengths[i] > 0.0) || !std::isfinite(params_.link_lengths[i]))
      throw InvalidInput("robot.links[" + std::to_string(i) + "]: expected a positive length, got " +
                         num(params_.link_lengths[i]));
  if (!params_.joint_limits.empty() && params_.joint_limits.size() != np)
    throw InvalidInput("robot.joint_limits: expected " + std::to_string(np) + " entries, got " +
                       std::to_string(params_.joint_limits.size()));
  if (!params_.gravity_weights.empty()) {
    if (params_.gravity_weights.size() != np)
      throw InvalidInput("robot.gravity.weights: expected " + std::to_string(np) + " weights, got " +
                         std::to_string(params_.gravity_weights.size()));
    if (!params_.vsa)
      throw InvalidInput("robot.gravity: gravity deflects only compliant joints; a rigid arm (no robot.vsa) "
                         "has no gravity model");
    for (size_t i = 0; i < np; ++i)
      if (!(params_.gravity_weights[i] >= 0.0) || !std::isfinite(params_.gravity_weights[i]))
        throw InvalidInput("robot.gravity.weights[" + std::to_string(i) + "]: expected a weight >= 0, got " +
                           num(params_.gravity_weights[i]));
  }
  if (!params_.transmission_ratios.empty()) {
    if (params_.transmission_ratios.size() != np)
      throw InvalidInput("robot.transmission_ratios: expected " + std::to_string(np) + " ratios, got " +
                         std::to_string(params_.transmission_ratios.size()));
    for (size_t i = 0; i < np; ++i)
      if (!(params_.transmission_ratios[i] > 0.0) || !std::isfinite(params_.transmission_ratios[i]))
        throw InvalidInput("robot.transmission_ratios[" + std::to_string(i) + "]: expected a ratio > 0, got " +
                           num(params_.transmission_ratios[i]));
  }
  if (params_.vsa) params_.vsa->validate();

  const int n = joint_coordinates();
  lower_.assign(static_cast<size_t>(n), -std::numeric_limits<double>::infinity());
  upper_.assign(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < params_.joint_limits.size(); ++i) {
    if (!params_.joint_limits[i]) continue;
    const auto& lim = *params_.joint_limits[i];
    if (!(lim.lower < lim.upper))
      throw InvalidInput("robot.joint_limits[" + std::to_string(i) + "]: expected lower < upper, got [" +
                         num(lim.lower) + ", " + num(lim.upper) + "]");
    lower_[i] = lim.lower;
    upper_[i] = lim.upper;
  }
  if (params_.vsa)
    for (size_t i = 0; i < np; ++i) {
      lower_[np + i] = params_.vsa->compliance_min;
      upper_[np + i] = params_.vsa->compliance_max;
    }
}

double PlanarChain::reach() const {
  return std::accumulate(params_.link_lengths.begin(), params_.link_lengths.end(), 0.0);
}

const VsaProfile& PlanarChain::vsa() const {
  if (!params_.vsa) throw InvalidInput("robot.vsa: the chain is rigid (no VSA configured)");
  return *params_.vsa;
}

void PlanarChain::check_configuration_size(Eigen::Index size) const {
  if (size != joint_coordinates())
    throw InvalidInput("joint configuration: expected " + std::to_string(joint_coordinates()) + " coordinates, got " +
                       std::to_string(size));
}

bool PlanarChain::has_limits(int i) const {
  return std::isfinite(lower_[static_cast<size_t>(i)]) || std::isfinite(upper_[static_cast<size_t>(i)]);
}

std::string PlanarChain::coordinate_name(int i) const {
  const int np = kinematic_joints();
  if (!has_vsa()) return "q" + std::to_string(i + 1);
  return i < np ? "qp" + std::to_string(i + 1) : "qc" + std::to_string(i - np + 1);
}

}  // namespace bb::rikc
