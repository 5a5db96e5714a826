#pragma once
// The reduced deformation (3.13) with NLopt as the alternative optimiser: L-BFGS with bounds
// (LD_LBFGS) or SLSQP (LD_SLSQP), on the same exact gradient.
#include "deform/ipopt_deformation.hpp"
#include "deform/optimizer.hpp"

namespace bb::deform {

/// optimizer: Optimizer::kNloptLbfgs or Optimizer::kNloptSlsqp.
/// `stop`: its deadline is NLopt's time limit, its cancel flag is polled at every evaluation.
[[nodiscard]] DeformationResult deform_with_nlopt(const ReducedDeformation& problem, Optimizer optimizer,
                                                  double relative_tolerance = 1e-12, int max_evaluations = 20000,
                                                  const TerminationCondition& stop = {});

}  // namespace bb::deform
