#pragma once
// The reduced deformation problem (3.13): the joint path is the spline through k nodes, node i
// moving along its bounded self-motion path q_i(psi_i) at task time t_i, so every node realises the
// task and the variables are the positions u_i in [psi_i,min, psi_i,max]. Free ends: the end nodes
// move; fixed: they stay at psi = 0 (3.2) (one of them only: the sub-tasks and windows of a task with
// fixed ends that touch a fixed end); periodic: node k is node 1 shifted by whole turns, with equal
// end slopes (3.3, docs/errata.md §12).
#include <Eigen/Core>
#include <vector>

#include "deform/path_cost.hpp"
#include "rikc/end_conditions.hpp"
#include "selfmotion/self_motion_path.hpp"

namespace bb::deform {

// The boundary conditions belong to the problem (rikc/end_conditions.hpp); the deformation uses them.
using rikc::holds_end;
using rikc::PathBoundary;
using rikc::to_string;

class ReducedDeformation {
 public:
  /// times: the k node times; node_paths: one bounded self-motion path per node (k - 1 when
  /// periodic: the last node is the first shifted by `shift`), each with psi = 0 at the initial
  /// path's node; compliance: the coordinates of the joint compliances' spline
  /// (spline_coordinates.hpp). Throws bb::InvalidInput when the sizes do not fit.
  ReducedDeformation(const rikc::PlanarChain& chain, rikc::Criterion criterion, std::vector<double> times,
                     std::vector<selfmotion::SelfMotionPath> node_paths, PathBoundary boundary,
                     Eigen::VectorXd shift = {}, ComplianceSpline compliance = ComplianceSpline::kLinear);

  [[nodiscard]] int variables() const { return static_cast<int>(variable_node_.size()); }
  void bounds(Eigen::VectorXd& lower, Eigen::VectorXd& upper) const;
  [[nodiscard]] Eigen::VectorXd initial() const { return Eigen::VectorXd::Zero(variables()); }
  /// G(u) and, when grad is given, dG/du = dG/ds_i . ds_i/dpsi_i (the chain rule through the spline,
  /// s the spline coordinates of node i's configuration q_i(psi_i)).
  double cost(const Eigen::VectorXd& u, Eigen::VectorXd* grad = nullptr) const;
  /// The exact Hessian d^2G/du^2 where W is separable: the node Hessian through dq_i/dpsi_i, plus
  /// dG/dq_i . d^2q_i/dpsi_i^2 on the diagonal. False where W is not separable.
  bool hessian(const Eigen::VectorXd& u, Eigen::MatrixXd& H) const;
  /// The node configurations (one row per independent node) for u.
  [[nodiscard]] Eigen::MatrixXd nodes(const Eigen::VectorXd& u) const;
  /// The same in spline coordinates: the values the spline interpolates (spline().evaluate of them
  /// and shift() gives (s, sdot) at t, coordinates().to_joint turns it into (q, qdot)).
  [[nodiscard]] Eigen::MatrixXd spline_nodes(const Eigen::VectorXd& u) const { return coordinates().to_spline(nodes(u)); }
  [[nodiscard]] const SplineCoordinates& coordinates() const { return cost_.coordinates(); }
  [[nodiscard]] const JointPathSpline& spline() const { return spline_; }
  /// q_k - q_1 for periodic ends; the same in spline coordinates (joint compliances do not wind).
  [[nodiscard]] const Eigen::VectorXd& shift() const { return shift_; }
  [[nodiscard]] const selfmotion::SelfMotionPath& node_path(int i) const { return paths_[static_cast<size_t>(i)]; }
  [[nodiscard]] int node_of_variable(int v) const { return variable_node_[static_cast<size_t>(v)]; }
  /// The variable of independent node i, -1 where the node is a held end.
  [[nodiscard]] int variable_of_node(int i) const { return node_variable_[static_cast<size_t>(i)]; }
  [[nodiscard]] const PathCost& path_cost() const { return cost_; }
  [[nodiscard]] const rikc::PlanarChain& chain() const { return chain_; }
  /// W(q) diagonal with each entry a function of its own coordinate (rikc::separable_weight): then
  /// the exact Hessian exists, and the sparse form (sparse_deformation.hpp) applies.
  [[nodiscard]] bool separable() const;
  /// Node i's arc length on its path for u (0 for a held end).
  [[nodiscard]] double psi_of(int node, const Eigen::VectorXd& u) const;

 private:
  // d s_i / dpsi and d^2 s_i / dpsi^2 of variable v's node in spline coordinates (Q: nodes(u))
  void node_derivatives(int v, const Eigen::VectorXd& u, const Eigen::MatrixXd& Q, Eigen::VectorXd& d1,
                        Eigen::VectorXd& d2) const;
  const rikc::PlanarChain& chain_;
  JointPathSpline spline_;
  PathCost cost_;
  std::vector<selfmotion::SelfMotionPath> paths_;
  Eigen::VectorXd shift_;
  std::vector<int> variable_node_, node_variable_;
};

}  // namespace bb::deform
