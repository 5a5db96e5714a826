#pragma once
// The one place that knows which arms the bb-algorithm supports: a chain and a task space in, the
// arm's bifurcation model (Step 1's analysis) out. Adding an arm is a folder beside planar_3r/ and
// one case here.
#include <memory>

#include "rikc/planar_chain.hpp"
#include "rikc/task_space.hpp"
#include "roadmap/bifurcation_model.hpp"

namespace bb::arms {

/// The bifurcation model for a chain and task space: today the rigid planar 3R on particle tasks;
/// throws bb::InvalidInput naming what is not supported otherwise.
[[nodiscard]] std::unique_ptr<roadmap::BifurcationModel> bifurcation_model_for(const rikc::PlanarChain& chain,
                                                                               const rikc::TaskSpace& space);

}  // namespace bb::arms
