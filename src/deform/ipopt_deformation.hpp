#pragma once
// The reduced deformation (3.13) solved with Ipopt, an interior-point method: bound constraints on
// the self-motion positions only, the exact gradient, and a limited-memory quasi-Newton Hessian.
#include <string>
#include <vector>

#include "core/termination.hpp"
#include "deform/reduced_deformation.hpp"

namespace bb::deform {

struct IpoptOptions {
  double tolerance = 1e-9;   ///< Ipopt's tol (scaled KKT error)
  int max_iterations = 2000;
  int print_level = 0;
  std::string derivative_test_file;  ///< when set: Ipopt's derivative checker runs and reports into this file
  bool derivative_test_second_order = true;  ///< check the Hessian too (when it is exact)
  bool exact_hessian = true;   ///< the exact Hessian where W is separable (25x faster on the quarter turn); limited-memory otherwise
};

struct DeformationResult {
  Eigen::VectorXd u;          ///< the optimal self-motion positions
  double cost_initial = 0.0;
  double cost = 0.0;
  int iterations = 0;
  bool converged = false;
  bool terminated = false;    ///< the termination condition stopped the optimiser (u: its last iterate)
  std::string status;         ///< the optimiser's return status, as text
  double seconds = 0.0;
  std::vector<int> at_bound;  ///< variables that ended on their self-motion bounds
};

/// `stop` is polled after every Ipopt iteration; when it fires, the result is the last iterate.
[[nodiscard]] DeformationResult deform_with_ipopt(const ReducedDeformation& problem, const IpoptOptions& options = {},
                                                  const TerminationCondition& stop = {});

}  // namespace bb::deform
