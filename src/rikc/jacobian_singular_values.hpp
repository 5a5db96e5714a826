#pragma once
// sigma_min / sigma_max of the task Jacobian: how far a configuration is from a singular one (the
// self-motion tracer's bifurcation test, the deformation's class guard, the planners' condition
// numbers). Called on every tracer step and every mesh point, so without an SVD where the task
// has two coordinates (the planar particle): from J J^T = [a b; b d], sigma_max^2 is its larger
// eigenvalue and sigma_min sigma_max = sqrt(det J J^T), with det J J^T summed from the 2 x 2
// minors of J (Cauchy-Binet), which has no cancellation near a singularity.
#include "rikc/types.hpp"

namespace bb::rikc {

/// sigma_min / sigma_max of J (0 for J = 0 and for a J with a non-finite entry); closed form for
/// 2 rows (at any scale of J), a Jacobi SVD otherwise.
[[nodiscard]] double relative_smallest_singular_value(const TaskJacobian& J);

}  // namespace bb::rikc
