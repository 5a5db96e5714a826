#pragma once
// The conventional full-space direct method the thesis argues against (Sec. 3.6), for comparison:
// the variables are all joint configurations at the k nodes, the task enters as equality
// constraints f(q_i) = x(t_i), joint limits as bounds; Ipopt with the sparse (block-diagonal)
// constraint Jacobian and, for rigid arms with a separable W, the exact sparse Lagrangian Hessian
// (the cost couples one coordinate across the nodes, the constraints the coordinates of one node);
// limited-memory otherwise. Same spline and same cost as the reduced problem.
#include <vector>

#include "deform/ipopt_deformation.hpp"
#include "deform/reduced_deformation.hpp"
#include "rikc/task_manipulation_path.hpp"

namespace bb::deform {

struct FullSpaceResult {
  Eigen::MatrixXd nodes;  ///< one row per independent node
  double cost_initial = 0.0, cost = 0.0;
  int iterations = 0;
  bool converged = false;
  double max_constraint_violation = 0.0;
  double seconds = 0.0;
  std::string status;
};

/// initial_nodes: one row per independent node (k, or k - 1 when periodic), realising the task.
[[nodiscard]] FullSpaceResult deform_full_space(const rikc::PlanarChain& chain, rikc::Criterion criterion,
                                                const rikc::TaskManipulationPath& task, std::vector<double> times,
                                                const Eigen::MatrixXd& initial_nodes, PathBoundary boundary,
                                                Eigen::VectorXd shift = {}, const IpoptOptions& options = {});

}  // namespace bb::deform
