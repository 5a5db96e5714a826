#pragma once
// The global cost (3.2) of a spline joint path, G = int 1/2 qdot^T W(q) qdot dt, by Gauss-Legendre
// quadrature on every knot interval, and its exact gradient with respect to the node values:
// dG/dq_i = sum_j w_j [db_i(t_j) W(q_j) qdot_j + b_i(t_j) 1/2 d(qdot^T W qdot)/dq (q_j)],
// evaluated in the spline's local form (each quadrature point sees two nodes and two knot second
// derivatives) and the adjoint of the spline equations: O(k) per evaluation.
#include <Eigen/Core>
#include <vector>

#include "deform/joint_path_spline.hpp"
#include "deform/spline_coordinates.hpp"
#include "rikc/actuator_map.hpp"
#include "rikc/planar_chain.hpp"

namespace bb::deform {

class PathCost {
 public:
  /// gauss_points per knot interval (1 to 5); 4 integrate the cost exactly for constant W. The
  /// spline runs in `coordinates` (spline_coordinates.hpp; default: the joint coordinates).
  PathCost(const rikc::PlanarChain& chain, rikc::Criterion criterion, const JointPathSpline& spline, int gauss_points = 4,
           SplineCoordinates coordinates = {});

  /// Y: one row per independent node (k, or k - 1 when periodic), one column per coordinate, in
  /// spline coordinates (coordinates().to_spline of the node configurations); shift: s_k - s_1 for
  /// a periodic spline (ignored otherwise). With dG_dY given, also the gradient in Y.
  double evaluate(const Eigen::MatrixXd& Y, const Eigen::VectorXd& shift, Eigen::MatrixXd* dG_dY = nullptr) const;
  /// The exact Hessian of G in the node values (spline coordinates) where W is separable
  /// (rikc::separable_weight): one m x m block per coordinate (coordinates do not couple). False
  /// where W is not separable.
  bool hessian(const Eigen::MatrixXd& Y, const Eigen::VectorXd& shift, std::vector<Eigen::MatrixXd>& blocks) const;
  /// The quadrature: times, weights and the spline's local form at each time.
  [[nodiscard]] const std::vector<double>& times() const { return t_; }
  [[nodiscard]] const std::vector<double>& weights() const { return w_; }
  [[nodiscard]] const std::vector<LocalWeights>& local_weights() const { return local_; }
  [[nodiscard]] const JointPathSpline& spline() const { return spline_; }
  [[nodiscard]] const rikc::PlanarChain& chain() const { return chain_; }
  [[nodiscard]] rikc::Criterion criterion() const { return criterion_; }
  [[nodiscard]] const SplineCoordinates& coordinates() const { return coordinates_; }

 private:
  const rikc::PlanarChain& chain_;
  rikc::Criterion criterion_;
  JointPathSpline spline_;  // a copy (cheap: sparse, its factors shared)
  std::vector<double> t_, w_;
  std::vector<LocalWeights> local_;
  int np_vsa_ = -1;  ///< the first joint compliance coordinate (-1: no VSAs)
  SplineCoordinates coordinates_;
};

}  // namespace bb::deform
