#pragma once
// The reduced deformation (3.13) with the spline's knot second derivatives as further variables:
// x = [u; M], minimise G(u, M) subject to the spline equations A M = R y(u) + r shift^T (one per
// knot and coordinate, joint_path_spline.hpp). Its feasible points are exactly the reduced
// problem's splines, so the two have the same optima; but each quadrature point of (3.2) now
// depends on two nodes and two knots only, so the Hessian of the Lagrangian and the constraint
// Jacobian are banded, and Ipopt's sparse factorisation costs O(k) per iteration where the dense
// reduced Hessian costs O(k^2) to form and O(k^3) to factorise. Exact second derivatives need W
// separable (rikc::separable_weight); elsewhere the reduced form with a quasi-Newton Hessian applies.
#include <Eigen/Core>
#include <unordered_map>
#include <vector>

#include "deform/reduced_deformation.hpp"

namespace bb::deform {

class SparseDeformation {
 public:
  /// The nodes' configurations and their first and second derivatives along their self-motion
  /// paths at one x (zero derivatives for a fixed node), in spline coordinates
  /// (spline_coordinates.hpp): shared by every evaluation at that x.
  struct NodeState {
    Eigen::MatrixXd Y, D1, D2;
  };

  /// Throws bb::InvalidInput where W is not separable (check `ReducedDeformation::separable()`).
  explicit SparseDeformation(const ReducedDeformation& problem);

  [[nodiscard]] int variables() const { return nu_ + m_ * n_; }
  [[nodiscard]] int constraints() const { return m_ * n_; }
  [[nodiscard]] int self_motion_variables() const { return nu_; }
  void bounds(Eigen::VectorXd& lower, Eigen::VectorXd& upper) const;
  /// The group of every row of Ipopt's KKT matrix (the variables, then the constraints): a knot's
  /// node position, its second derivatives and its spline equations (block_kkt_factorisation.hpp).
  [[nodiscard]] std::vector<int> kkt_groups() const;
  /// u = 0 and the knot second derivatives of the initial path's spline.
  [[nodiscard]] Eigen::VectorXd initial() const;

  void nodes(const Eigen::Ref<const Eigen::VectorXd>& x, NodeState& s) const;
  /// G (3.2) and, when grad is given, its gradient in x.
  double objective(const Eigen::Ref<const Eigen::VectorXd>& x, const NodeState& s, double* grad) const;
  /// The spline equations' residuals A M - R y(u) - r shift^T (row r, coordinate c at r n + c).
  void constraint_values(const Eigen::Ref<const Eigen::VectorXd>& x, const NodeState& s, double* g) const;

  /// The sparsity of the constraint Jacobian and of the lower triangle of the Lagrangian's Hessian.
  [[nodiscard]] const std::vector<int>& jacobian_rows() const { return jac_row_; }
  [[nodiscard]] const std::vector<int>& jacobian_cols() const { return jac_col_; }
  void jacobian_values(const NodeState& s, double* values) const;
  [[nodiscard]] const std::vector<int>& hessian_rows() const { return hess_row_; }
  [[nodiscard]] const std::vector<int>& hessian_cols() const { return hess_col_; }
  /// sigma d^2G/dx^2 + sum_j lambda_j d^2g_j/dx^2, lower triangle, in hessian_rows/cols order.
  void hessian_values(const Eigen::Ref<const Eigen::VectorXd>& x, const NodeState& s, double sigma, const double* lambda,
                      double* values) const;

 private:
  int mi(int node, int c) const { return nu_ + node * n_ + c; }
  int hessian_entry(int row, int col);  // construction: the index of (row, col) (lower triangle)

  const ReducedDeformation& problem_;
  int m_ = 0, n_ = 0, nu_ = 0;
  std::vector<int> var_;  // the variable of each independent node, -1 when fixed
  // the Jacobian: constant entries A(r, s), and -R(r, s) dy_sc/du_s
  std::vector<int> jac_row_, jac_col_;
  std::vector<double> jac_coef_;
  std::vector<int> jac_node_, jac_coord_;  // -1: a constant entry
  // the Hessian's entries per knot interval (-1 where a node is fixed): uu(p, q) p >= q, then
  // um(p, q, c) (u of node p with M of node q), then mm(p, q, c) p >= q
  std::vector<int> hess_row_, hess_col_;
  std::vector<std::vector<int>> interval_entries_;
  std::vector<int> diagonal_;  // (u_s, u_s) per node, -1 when fixed
  std::unordered_map<long long, int> index_;  // construction only
};

}  // namespace bb::deform
