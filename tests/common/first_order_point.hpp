#pragma once
// A first-order point of the reduced deformation problem (shared by the deformation tests).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>

#include "deform/reduced_deformation.hpp"

namespace bb::deform {

// Both forms optimise the same function over the same set. Each optimum is a first-order point of
// the reduced problem (the projected reduced gradient below 1e-6 relative: Ipopt's tol is 1e-9 on
// the scaled KKT error, plus the bound multipliers' complementarity); where the synthetic VSA paths
// make the cost non-convex the two forms' different iterates may reach different local optima, so
// the costs are compared on the rigid arms (constant W), to 1e-8 relative.
inline bool first_order_point(const ReducedDeformation& problem, const Eigen::VectorXd& u, std::string* why) {
  Eigen::VectorXd g, lo, hi;
  problem.cost(u, &g);
  problem.bounds(lo, hi);
  const double scale = std::max(1.0, g.cwiseAbs().maxCoeff());
  for (int v = 0; v < u.size(); ++v) {
    const bool at_lower = u[v] - lo[v] < 1e-6, at_upper = hi[v] - u[v] < 1e-6;
    const bool ok = at_lower ? g[v] > -1e-6 * scale : at_upper ? g[v] < 1e-6 * scale : std::abs(g[v]) < 1e-6 * scale;
    if (!ok) {
      *why = "variable " + std::to_string(v) + ": u " + std::to_string(u[v]) + ", gradient " + std::to_string(g[v]);
      return false;
    }
  }
  return true;
}

}  // namespace bb::deform
