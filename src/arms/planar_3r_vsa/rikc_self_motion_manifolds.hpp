#pragma once
// The RIKC self-motion manifolds of a planar 3R arm with a VSA at every joint on a particle-planar
// compliance task, x = [x, y, C11, C12, C22] (Sec. 4.2.2). In the dexterous W-sheet (the distal
// link turns fully about the tip) the kinematic self-motions are the two closed four-bar manifolds,
// elbow up and down, parametrised by the tip orientation psi = q_p1 + q_p2 + q_p3. Given q_p the
// joint compliances are the unique solution of the 3x3 linear system C_x = sum_i q_ci t_i t_i^T
// (2.14), singular exactly where two twists align (4.3): a+ / a- (t2 || t3, q_p3 = 0 / pi) and
// b+ / b- (t1 || t3, link 3 along the tip's radius pointing out / in). There q_c diverges, so each
// kinematic manifold falls into four open RIKC manifolds, eight in all (4.4), each named by its
// identification number: 1-4 elbow up, 5-8 elbow down, between the bounding cases
// {a+, b+}, {b+, a-}, {a-, b-}, {b-, a+} (Fig. 4.4). Everything is closed form but the feasible
// bounds (where a compliance reaches its VSA limit), found by sampling and root finding.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "rikc/actuator_map.hpp"
#include "rikc/planar_chain.hpp"
#include "rikc/types.hpp"

namespace bb::arms {

/// The elbow pose: up is sin q_p2 < 0, the elbow on the left of the directed line from the base to
/// the wrist (the thesis's crank start, q_p2 = -70 deg, is elbow up); down is sin q_p2 > 0.
enum class Elbow { kUp = 0, kDown = 1 };
/// The twist alignment cases (4.3) in the order of Fig. 4.4.
enum class TwistAlignment { kAPlus = 0, kBPlus = 1, kAMinus = 2, kBMinus = 3 };

[[nodiscard]] std::string to_string(Elbow elbow);
[[nodiscard]] std::string to_string(TwistAlignment alignment);  ///< "a+", "b+", "a-", "b-"

/// One open RIKC self-motion manifold: psi in (psi_lower, psi_upper), psi_upper - psi_lower < 2 pi.
struct RikcManifold {
  int id = 0;  ///< identification number 1..8
  Elbow elbow = Elbow::kUp;
  TwistAlignment lower = TwistAlignment::kAPlus, upper = TwistAlignment::kBPlus;
  double psi_lower = 0.0, psi_upper = 0.0;
};

/// A bound of a feasible self-motion path: the joint coordinate saturated there (3, 4, 5 for
/// q_c1..q_c3; the kinematic joints have limits only if the chain gives them), or -1 where the path
/// runs into the manifold's twist alignment (only at a coregular value, where q_c stays finite).
struct RikcPathBound {
  double psi = 0.0;
  int coordinate = -1;
  bool at_upper_limit = false;
};

/// A feasible self-motion path: a connected interval of feasible configurations on one manifold.
struct RikcFeasiblePath {
  int manifold = 0;  ///< identification number
  Elbow elbow = Elbow::kUp;
  RikcPathBound lower, upper;
};

/// The identification number of psi (any real) among an elbow pose's four manifolds.
[[nodiscard]] int manifold_containing(const std::array<RikcManifold, 4>& manifolds, double psi);

class RikcSelfMotionManifolds {
 public:
  /// Throws bb::InvalidInput unless the chain has 3 kinematic joints with VSAs and
  /// l3 < min(l1, l2) (otherwise no tip point lets link 3 turn fully: no dexterous W-sheet).
  explicit RikcSelfMotionManifolds(rikc::PlanarChain chain);

  [[nodiscard]] const rikc::PlanarChain& chain() const { return chain_; }

  /// |p| in [inner, outer]: the dexterous W-sheet, where link 3 turns fully about the tip.
  [[nodiscard]] double dexterous_inner() const { return inner_; }
  [[nodiscard]] double dexterous_outer() const { return outer_; }
  [[nodiscard]] bool dexterous(const Vector2& p) const;
  /// Throws bb::InvalidInput naming t (when t >= 0) and |p| when p lies outside the dexterous W-sheet
  /// (there the alignment cases are others, Sec. 4.2.2, and this model does not hold).
  void require_dexterous(const Vector2& p, double t) const;

  /// The kinematic configuration q_p(psi) of an elbow pose at tip p, and dq_p/dpsi.
  void kinematic_configuration(const Vector2& p, Elbow elbow, double psi, Eigen::Vector3d& q_p,
                               Eigen::Vector3d* dq_p = nullptr) const;
  /// The kinematic configuration of an alignment case (closed form) and its tip orientation.
  [[nodiscard]] Eigen::Vector3d alignment_configuration(const Vector2& p, Elbow elbow, TwistAlignment alignment) const;

  /// The four manifolds of an elbow pose at p, increasing in psi from psi_lower of the first, whose
  /// lower case is a+ (psi_lower = the a+ orientation, in (-pi, pi]). Throws bb::InvalidInput when p
  /// is not dexterous or the cases do not alternate a, b, a, b (which the dexterous sheet rules out).
  [[nodiscard]] std::array<RikcManifold, 4> manifolds(const Vector2& p, Elbow elbow) const;
  /// The identification number of psi (any real) on an elbow pose's kinematic manifold at p.
  [[nodiscard]] int manifold_id(const Vector2& p, Elbow elbow, double psi) const;
  /// The elbow pose of a kinematic configuration at tip p: the one whose q_p(psi), psi = the sum of
  /// q_p, is q_p up to whole turns (to tol rad per joint); none when neither is (q_p not at p).
  [[nodiscard]] std::optional<Elbow> elbow_of(const Vector2& p, const Eigen::Vector3d& q_p, double tol = 1e-6) const;
  /// The manifold with an identification number at p.
  [[nodiscard]] RikcManifold manifold(const Vector2& p, int id) const;

  /// r_1, r_2, r_3: joint i to the tip at a kinematic configuration (t_i = Omega r_i).
  [[nodiscard]] std::array<Vector2, 3> moment_arms(const Eigen::Vector3d& q_p) const;
  /// The joint compliances q_c realising the task compliance C at kinematic configuration q_p: the
  /// 3x3 system sort(C) = sum_i q_ci sort(t_i t_i^T) (2.14); with dq_p given, dq_c = -A^-1 (dA) q_c
  /// along it. Returns the determinant of A with unit columns: |det| in [0, 1], zero exactly at a
  /// twist alignment (q_c is then not computed).
  double compliance_synthesis(const Eigen::Vector3d& q_p, const Eigen::Matrix2d& C, Eigen::Vector3d& q_c,
                              const Eigen::Vector3d* dq_p = nullptr, Eigen::Vector3d* dq_c = nullptr) const;
  /// The whole configuration q = [q_p; q_c] at psi on the task point x = [p; sort(C)], and dq/dpsi.
  /// False (q unset) where |det| < 1e-14, on an alignment.
  bool configuration(const TaskVector& x, Elbow elbow, double psi, JointVector& q, JointVector* dq = nullptr) const;
  /// True when every coordinate of q lies within the chain's limits.
  [[nodiscard]] bool within_limits(const JointVector& q) const;

  /// Every feasible self-motion path of the task point x (dexterous), manifold by manifold (ids
  /// increasing), each bound located to 1e-13 in psi. A path narrower than the sampling (the arc
  /// divided into samples_per_manifold) can be missed. Throws bb::InvalidInput when p is not
  /// dexterous.
  [[nodiscard]] std::vector<RikcFeasiblePath> feasible_paths(const TaskVector& x, int samples_per_manifold = 2048) const;
  /// The W-length of a feasible path (the metric of the tracer's arc length, (3.6)): adaptive
  /// Gauss-Kronrod quadrature of sqrt(q'^T W q') over psi on each of `pieces` pieces (1e-10 relative).
  [[nodiscard]] double length(const TaskVector& x, const RikcFeasiblePath& path, rikc::Criterion criterion,
                              int pieces = 8) const;

 private:
  rikc::PlanarChain chain_;
  double l1_, l2_, l3_;
  double inner_, outer_;
};

}  // namespace bb::arms
