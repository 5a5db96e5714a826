#pragma once
// Saturation in the Null Space (Flacco, De Luca, Khatib 2015, ref. 42), basic algorithm, in the
// weighted form of (2.35) and with pre-saturated coordinates (the boundary-edge planner, Sec. 4.4.1).
//
// With a full weight W, (2.35) S W^-1/2 (J W^-1/2 S)^# is exact only for diagonal W. We solve the
// problem it stands for exactly: the saturated velocities are fixed and the free ones minimise the
// W-norm of the whole velocity about the preferred one, which is the weighted pseudoinverse of
// J_f with weight W_ff about the preferred velocity p_f = qN_f - W_ff^-1 W_fs (v_s - qN_s). For
// diagonal W this is (2.35).
#include <cstdint>

#include "instant/weighted_pseudoinverse.hpp"
#include "rikc/types.hpp"

namespace bb::instant {

using CoordinateMask = std::uint32_t;  ///< bit i: coordinate i
static_assert(kMaxJointCoordinates <= 32);

struct SnsProblem {
  const TaskJacobian* J = nullptr;          ///< m x n
  const JointMatrix* W = nullptr;           ///< n x n, positive definite
  const TaskVector* xdot = nullptr;         ///< required task velocity
  const JointVector* preferred = nullptr;   ///< qdot_N of (2.7); null means zero
  const JointVector* lower = nullptr;       ///< velocity bounds (2.9), -inf where unbounded
  const JointVector* upper = nullptr;
  CoordinateMask presaturated = 0;          ///< coordinates held at a given velocity from the start
  const JointVector* presaturated_velocity = nullptr;  ///< their velocities (entries outside the mask unused)
};

enum class SnsStatus {
  kFeasible,    ///< the full task velocity with every bound satisfied
  kInfeasible,  ///< rank(J S) < m or the saturated velocities alone break a bound: no admissible velocity
  kBadWeight,   ///< W (restricted to the free coordinates) is not positive definite
};

struct SnsResult {
  SnsStatus status = SnsStatus::kFeasible;
  CoordinateMask saturated = 0;  ///< pre-saturated plus saturated by the algorithm
  double task_scale = 1.0;       ///< the largest task scaling that was admissible (1 when feasible)
  PseudoinverseInfo last;        ///< rank information of the last reduced problem
  int iterations = 0;
};

class SnsSolver {
 public:
  double rank_tolerance = 1e-10;
  double velocity_tolerance = 1e-12;  ///< a bound counts as broken beyond this

  /// qdot: the solution (valid when feasible). Allocation free.
  SnsResult solve(const SnsProblem& problem, JointVector& qdot);

  /// The reduced weighted solve alone for a given saturated set: qdot_f W-closest to the preferred
  /// velocity with J qdot = b, saturated coordinates at `fixed`. Used for the Newton correction.
  PseudoinverseInfo solve_fixed(const TaskJacobian& J, const JointMatrix& W, const TaskVector& b,
                                CoordinateMask saturated, const JointVector& fixed, JointVector& qdot);

 private:
  // Reduced problem on the free coordinates of `saturated`; a: response to xdot, c: the rest.
  PseudoinverseInfo reduce(const SnsProblem& p, CoordinateMask saturated, const JointVector& fixed);

  int free_count_ = 0;
  int free_index_[kMaxJointCoordinates] = {};
  TaskJacobian Jf_;
  JointMatrix Wff_;
  WeightedPseudoinverse pinv_;
  JointVector a_, c_, pref_, tmp_, fixed_;
  TaskVector b_;
};

}  // namespace bb::instant
