#pragma once
// The reduced deformation (3.13) solved with Ipopt, an interior-point method: bound constraints on
// the self-motion positions, the exact gradient, and where W is separable the exact Hessian, by
// default in the sparse form (sparse_deformation.hpp); elsewhere a limited-memory Hessian.
#include <string>
#include <vector>

#include "core/termination.hpp"
#include "deform/reduced_deformation.hpp"

namespace bb::deform {

/// How the reduced problem reaches Ipopt where the Hessian is exact: sparse (the knot second
/// derivatives as variables, a banded Hessian: O(k) per iteration) or dense (the node positions
/// only, a dense Hessian: O(k^3)). Both have the same optima, but not the same iterations: the
/// sparse form's Lagrangian carries the curvature of every node's self-motion path through
/// multipliers Ipopt has to estimate, and where that curvature is large (near the singularity
/// branches of Ch. 4) its Hessian is indefinite at nearly every iterate, Ipopt regularises every
/// step and crawls (4000 iterations without converging on a crank route the dense form solves in
/// 26). kAuto: sparse, and a sparse solve that regularises crawl_iterations consecutive steps
/// continues in the dense form from its last iterate.
enum class DeformationForm { kAuto, kSparse, kDense };
[[nodiscard]] const char* to_string(DeformationForm form);
[[nodiscard]] DeformationForm deformation_form_from_string(const std::string& text, const std::string& key);

/// Ipopt's linear solver: MUMPS (Debian's Ipopt default; not thread-safe, so one Ipopt solve at a
/// time in the process) or the toolkit's factorisations (ldl_linear_solver.hpp; reentrant, so
/// solves on several threads run at once): the dense form's positive definite systems by AMD's
/// LDL^T, the sparse form's saddle points by a block LDL^T over its knots with Bunch-Kaufman
/// pivoting inside each (block_kkt_factorisation.hpp), dense where it does not trust its
/// elimination; a deformation runs again with MUMPS where neither applies (Ipopt's restoration
/// phase, a matrix too large to factorise dense: DeformationResult::mumps_after_block).
enum class LinearSolver { kMumps, kLdl };
[[nodiscard]] const char* to_string(LinearSolver solver);

struct IpoptOptions {
  double tolerance = 1e-9;   ///< Ipopt's tol (scaled KKT error)
  int max_iterations = 2000;
  int print_level = 0;
  std::string derivative_test_file;  ///< when set: Ipopt's derivative checker runs and reports into this file
  bool derivative_test_second_order = true;  ///< check the Hessian too (when it is exact)
  double derivative_test_perturbation = 1e-6;  ///< the checker's relative forward-difference step
  bool exact_hessian = true;   ///< the exact Hessian where W is separable (25x faster on the quarter turn); limited-memory otherwise
  DeformationForm form = DeformationForm::kAuto;
  /// kAuto: this many consecutive regularised sparse steps, then dense (100 since session 22: at 25,
  /// with the block LDL^T, a window of random12_s20261215_0 continued dense for 53 s, docs/performance.md)
  int crawl_iterations = 100;
  LinearSolver linear_solver = LinearSolver::kLdl;
  /// kLdl, the sparse form: the largest multiplier of the block LDL^T it trusts; above it the same
  /// matrix is factorised dense (ldl_linear_solver.hpp, BlockKktScope::kMaxGrowth)
  double block_max_growth = 1e12;
  /// > 0: an iterate within this distance of a self-motion bound that only the prescribed arc length
  /// sets (not a limit or a bifurcation) ends the solve there (DeformationResult::stopped_at_arc_bound;
  /// at_bound has the variables within it). path_deformer sets it in the rounds it may re-centre
  /// after (DeformOptions::recentre_within); 0: every solve runs to its convergence.
  double arc_stop_distance = 0.0;
};

struct DeformationResult {
  Eigen::VectorXd u;          ///< the optimal self-motion positions
  double cost_initial = 0.0;
  double cost = 0.0;
  int iterations = 0;
  bool converged = false;
  bool terminated = false;    ///< the termination condition stopped the optimiser (u: its last iterate)
  /// stopped at an iterate within IpoptOptions::arc_stop_distance of an arc bound (u: that iterate)
  bool stopped_at_arc_bound = false;
  std::string status;         ///< the optimiser's return status, as text
  double seconds = 0.0;
  std::vector<int> at_bound;  ///< variables that ended on their self-motion bounds
  /// the form of the last solve, and whether kAuto's sparse solve continued in the dense form
  DeformationForm form = DeformationForm::kDense;
  bool dense_after_sparse = false;
  /// the sparse form's block LDL^T refused a factorisation and the solve ran again with MUMPS
  bool mumps_after_block = false;
};

/// `stop` is polled after every Ipopt iteration; when it fires, the result is the last iterate.
[[nodiscard]] DeformationResult deform_with_ipopt(const ReducedDeformation& problem, const IpoptOptions& options = {},
                                                  const TerminationCondition& stop = {});

}  // namespace bb::deform
