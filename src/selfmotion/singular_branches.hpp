#pragma once
// The branches of the self-motion through a singular configuration q_s (a bifurcation point at a
// coregular value, Sec. 3.4.4, 4.3.4). With rank J = m - 1 the null space of J W^-1/2 is a plane
// {a d1 + b d2}; a branch tangent d also satisfies the second-order condition
// u^T D^2 f(q_s)[d, d] = 0 with u the left null vector of J (the bifurcation equation, cf. ref. 72):
// a quadratic in (a, b) with two real lines at a simple bifurcation point, hence four half-branches.
// Two of them may be one loop (the kinematic figure-eight of Fig. 3.4: two branches); in the RIKC
// case of Fig. 4.5 all four are distinct.
#include <vector>

#include "selfmotion/self_motion_tracer.hpp"

namespace bb::selfmotion {

/// The four unit-W-speed half-branch directions at q_s, or none when q_s is an isolated solution
/// (the quadratic has no real root). Throws bb::InvalidInput when q_s is not singular.
[[nodiscard]] std::vector<JointVector> branch_directions(SelfMotionTracer& tracer, const JointVector& q_s,
                                                         double singular_tolerance = 1e-6);

struct SingularBranches {
  std::vector<JointVector> directions;   ///< the four half-branch directions
  std::vector<SelfMotionPath> branches;  ///< distinct branches, each starting at q_s (psi = 0)
  std::vector<int> branch_of_direction;  ///< which branch leaves q_s along each direction
};

/// Traces a branch out of q_s along each half-direction (a first point at arc length `offset`,
/// corrected onto x orthogonally to the direction), and merges half-branches that are one loop.
[[nodiscard]] SingularBranches trace_branches(SelfMotionTracer& tracer, const TaskVector& x, const JointVector& q_s,
                                              double offset = 1e-4);

}  // namespace bb::selfmotion
