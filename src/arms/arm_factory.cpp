#include "arms/arm_factory.hpp"

#include <string>

#include "arms/planar_3r/planar_three_r_bifurcations.hpp"

namespace bb::arms {

std::unique_ptr<roadmap::BifurcationModel> bifurcation_model_for(const rikc::PlanarChain& chain, const rikc::TaskSpace& space) {
  if (chain.kinematic_joints() == 3 && !chain.has_vsa() && space.kind == rikc::TaskKind::kParticlePlanar && !space.compliance)
    return std::make_unique<PlanarThreeRBifurcations>(chain, space);
  throw InvalidInput("roadmap: no bifurcation model for a " + std::to_string(chain.kinematic_joints()) + "-joint chain" +
                     (chain.has_vsa() ? " with VSAs" : "") + " on a " + space.name() +
                     " task; the bb-algorithm needs one degree of redundancy and today supports rigid planar 3R arms on "
                     "particle_planar tasks");
}

}  // namespace bb::arms
