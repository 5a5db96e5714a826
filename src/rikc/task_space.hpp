#pragma once
// The task space X (Sec. 2.2.2): kinematic coordinates x_p (particle planar: m_p = 2, position;
// general planar: m_p = 3, position and orientation psi) and, for compliance tasks, the upper
// triangle of C_x, x_c = sort(C_x) row by row (2.11). Kinematics-only tasks (RIK) have no x_c.
#include <string>

#include "rikc/types.hpp"

namespace bb::rikc {

enum class TaskKind { kParticlePlanar, kGeneralPlanar };

struct TaskSpace {
  TaskKind kind = TaskKind::kParticlePlanar;
  bool compliance = true;  ///< x = [x_p; x_c] (RIKC) or x = x_p (RIK)

  [[nodiscard]] int kinematic_dim() const { return kind == TaskKind::kParticlePlanar ? 2 : 3; }
  /// m_c = m_p (m_p + 1) / 2, or 0 without compliance.
  [[nodiscard]] int compliance_dim() const {
    const int mp = kinematic_dim();
    return compliance ? mp * (mp + 1) / 2 : 0;
  }
  [[nodiscard]] int dim() const { return kinematic_dim() + compliance_dim(); }
  /// Index of the orientation coordinate psi in x, or -1 (particle tasks).
  [[nodiscard]] int orientation_index() const { return kind == TaskKind::kGeneralPlanar ? 2 : -1; }
  /// "x", "y", "psi", "C11", "C12", ...
  [[nodiscard]] std::string coordinate_name(int i) const;
  [[nodiscard]] std::string name() const;
};

/// sort(C): the upper triangle of a symmetric m_p x m_p matrix, row by row (2.11).
template <typename Out>
void sort_upper(const ComplianceMatrix& c, Out&& out) {
  int k = 0;
  for (int i = 0; i < c.rows(); ++i)
    for (int j = i; j < c.cols(); ++j) out[k++] = c(i, j);
}

/// The inverse of sort_upper: a symmetric matrix from its upper triangle.
template <typename In>
ComplianceMatrix unsort_upper(const In& in, int mp) {
  ComplianceMatrix c(mp, mp);
  int k = 0;
  for (int i = 0; i < mp; ++i)
    for (int j = i; j < mp; ++j) c(i, j) = c(j, i) = in[k++];
  return c;
}

/// The task difference f(q) - x(t) with orientation taken modulo 2 pi, into (-pi, pi].
void task_difference(const TaskSpace& space, const TaskVector& a, const TaskVector& b, TaskVector& out);


}  // namespace bb::rikc
