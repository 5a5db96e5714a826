#pragma once
// Fixed-capacity Eigen types for the RIKC spaces. Sizes are set at run time (a chain has n_p joints)
// but bounded at compile time, so these live on the stack and never touch the heap: the per-step
// kernels of the planners allocate nothing.
#include <Eigen/Core>
#include <string>

#include "core/angles.hpp"
#include "core/error.hpp"

namespace bb {

inline constexpr int kMaxKinematicJoints = 8;                        // n_p
inline constexpr int kMaxJointCoordinates = 2 * kMaxKinematicJoints;  // n = 2 n_p with VSAs
inline constexpr int kMaxKinematicTask = 3;                          // m_p (general planar)
inline constexpr int kMaxTaskCoordinates = 9;                        // m = m_p + m_c

template <int MaxRows, int MaxCols>
using BoundedMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, MaxRows, MaxCols>;
template <int MaxRows>
using BoundedVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, MaxRows, 1>;

using JointVector = BoundedVector<kMaxJointCoordinates>;       // q = [q_p; q_c], phi, qdot
using KinematicVector = BoundedVector<kMaxKinematicJoints>;    // q_p, q_c, g(q_p)
using TaskVector = BoundedVector<kMaxTaskCoordinates>;         // x = [x_p; x_c]
using TaskJacobian = BoundedMatrix<kMaxTaskCoordinates, kMaxJointCoordinates>;  // J_x_q (m x n)
using JointMatrix = BoundedMatrix<kMaxJointCoordinates, kMaxJointCoordinates>;  // W, J_phi_q
using KinematicMatrix = BoundedMatrix<kMaxKinematicJoints, kMaxKinematicJoints>;
using ComplianceMatrix = BoundedMatrix<kMaxKinematicTask, kMaxKinematicTask>;   // C_x (m_p x m_p)
using TwistVector = BoundedVector<kMaxKinematicTask>;                          // t_i (m_p)
using Vector2 = Eigen::Vector2d;

}  // namespace bb
