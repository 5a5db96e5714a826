#pragma once
// Self-motion path tracing by arc length in the W-metric (3.5)-(3.6) for one degree of redundancy:
// dq/dpsi = W^-1/2 n, n the unit null vector of J W^-1/2 (docs/errata.md §4), integrated with the
// Dormand-Prince step in psi and Newton-corrected onto the task point after every step. Each
// direction stops, located to `location_tolerance` in psi, at a joint or compliance limit, a
// singularity (the sign change of det[J W^-1/2; n^T], where sigma_min(J) reaches zero), the return
// to the start (a closed manifold, angles modulo 2 pi) or the maximum arc length.
//
// At a coregular task point the trace, kept on the task only to the Newton tolerance (1e-12), passes
// the bifurcation point at a distance of about the square root of that (1e-6) instead of through it;
// a singularity is therefore detected as a local minimum of sigma_min(J) / sigma_max(J) below
// `singular_tolerance` (or a sign change of the determinant), and the singular configuration is
// then refined by Gauss-Newton on f(q) = x, J(q)^T u = 0, |u| = 1 to 1e-10.
#include <Eigen/Cholesky>
#include <optional>
#include <string>
#include <vector>

#include "core/termination.hpp"
#include "instant/dormand_prince.hpp"
#include "instant/weighted_pseudoinverse.hpp"
#include "rikc/actuator_map.hpp"
#include "rikc/planar_chain.hpp"
#include "rikc/task_space.hpp"
#include "selfmotion/self_motion_path.hpp"

namespace bb::selfmotion {

struct TraceOptions {
  rikc::Criterion criterion = rikc::Criterion::kActuatorVelocity;  ///< the metric W of the arc length
  double initial_step = 1e-3;         ///< first arc-length step
  double max_step = 0.05;             ///< largest arc-length step
  double min_step = 1e-12;            ///< below this the trace stops as failed
  double relative_tolerance = 1e-10;  ///< Runge-Kutta local error control on q
  double absolute_tolerance = 1e-12;
  double newton_tolerance = 1e-12;    ///< max-norm task error after each correction
  int max_newton_iterations = 8;
  double max_turn = 0.2;              ///< largest angle (rad) between successive tangents in one step
  double max_arc_length = 50.0;       ///< per direction
  double closure_tolerance = 1e-6;    ///< distance to the start that counts as a return
  double location_tolerance = 1e-10;  ///< stops are located to this arc length
  double singular_tolerance = 1e-5;   ///< a local minimum of sigma_min(J) / sigma_max(J) below this is a singularity
  bool both_directions = true;        ///< trace backward too when the forward trace does not close
  int max_steps = 200000;

  /// Throws bb::InvalidInput naming the offending option.
  void validate() const;
};

/// Why a trace could not start (kTraced: it did). Numerical outcomes, not misuse.
enum class TraceStatus {
  kTraced,
  kStartOutsideLimits,  ///< the start configuration is outside the limits
  kStartOffTask,        ///< the start does not converge onto the task point, or lies more than 1e-6 off it
  kStartSingular,       ///< no unique tangent at the start (a singular configuration)
  kTerminated,          ///< the termination condition stopped it before the first step
  kDegenerate,          ///< the samples do not increase in arc length (no valid path to build)
};
[[nodiscard]] const char* to_string(TraceStatus status);

struct TraceOutcome {
  TraceStatus status = TraceStatus::kTraced;
  std::string message;                ///< why not traced, naming the values
  std::optional<SelfMotionPath> path; ///< when traced (its ends may be kTerminated)
};

class SelfMotionTracer {
 public:
  /// The chain and the task space must fit with one degree of redundancy (n - m = 1).
  SelfMotionTracer(const rikc::PlanarChain& chain, rikc::TaskSpace space, TraceOptions options = {});

  /// The self-motion path through q0 (first Newton-corrected onto x) at task point x, forward along
  /// `direction` (or the orientation with det[J W^-1/2; n^T] > 0) and, unless it closes, backward.
  /// psi = 0 at q0. A direction that `stop` ends is a partial path with a kTerminated stop. Throws
  /// bb::InvalidInput only for misuse (sizes); a start that cannot be traced is a status.
  [[nodiscard]] TraceOutcome try_trace(const TaskVector& x, const JointVector& q0, const JointVector* direction = nullptr,
                                       const TerminationCondition& stop = {});
  /// The same for a start given by the caller as on the task: throws bb::InvalidInput with the
  /// status's message when it cannot be traced (outside the limits, off the task, singular).
  [[nodiscard]] SelfMotionPath trace(const TaskVector& x, const JointVector& q0, const JointVector* direction = nullptr,
                                     const TerminationCondition& stop = {});

  /// `path` (traced by a tracer of these options at task point x) re-centred on psi = centre: what
  /// try_trace from path.configuration(centre) gives, the path reaching max_arc_length either side
  /// of centre (psi = 0 there) or stopping short of it, but for the tracing already done. Its samples
  /// inside the new range are kept; an end inside the old range is cut there, one step from the
  /// kept sample next to it; an end past the old one where that stopped at its maximum arc length is
  /// traced on from it; an end the old path stopped at otherwise (a limit, a singularity, a failed
  /// or terminated trace) stays. The centre becomes a sample (a step from its neighbour), or moves
  /// onto a sample less than 1e-5 away. A closed path is only re-based. Where a piece cannot be
  /// reused (a step fails, an extension closes or finds a singularity in the old path's last step,
  /// a one-way tracer) the path is traced afresh from path.configuration(centre). Throws
  /// bb::InvalidInput for a centre outside an open path or misfitting sizes.
  [[nodiscard]] TraceOutcome recentre(const TaskVector& x, const SelfMotionPath& path, double centre,
                                      const TerminationCondition& stop = {});

  /// The unit-W-speed tangent at q, oriented along ref (or det > 0 without ref); test receives
  /// det[J W^-1/2; n^T] for that orientation. False where J W^-1/2 has rank < m.
  bool tangent(const JointVector& q, const JointVector* ref, JointVector& dq, double* test = nullptr);
  /// Minimum-W-norm Newton correction of q onto x; false if it does not converge.
  bool correct(const TaskVector& x, JointVector& q);
  /// sigma_min(J) / sigma_max(J) at q.
  double relative_smallest_singular(const JointVector& q);
  /// The singular configuration near q_guess realising x (Gauss-Newton on f(q) = x, J^T u = 0,
  /// |u| = 1); false if it does not converge to 1e-10 within 30 iterations.
  bool locate_singularity(const TaskVector& x, const JointVector& q_guess, JointVector& q_s);

  [[nodiscard]] const TraceOptions& options() const { return options_; }
  [[nodiscard]] const rikc::PlanarChain& chain() const { return chain_; }
  [[nodiscard]] const rikc::TaskSpace& space() const { return space_; }

 private:
  struct Half {
    std::vector<double> psi;
    std::vector<JointVector> q, dq;
    SelfMotionStop stop;
    JointVector shift;
  };
  struct Step {
    JointVector q, dq;
    double test = 0.0;
    bool ok = false;
  };
  /// The sample before a trace's start on the same path (a continued trace): its sigma_min test
  /// then sees the start's neighbourhood as an interior sample's.
  struct Prior {
    JointVector q, dq;  ///< dq oriented along the trace
    double h = 0.0;     ///< arc length from it to the start
  };
  Half trace_one(const TaskVector& x, const JointVector& q0, const JointVector& t0, const TerminationCondition& stop,
                 double max_arc_length, const Prior* prior = nullptr);
  /// The step of length h from q, whose tangent is dq (oriented: tangent(q, &dq) == dq, the first
  /// stage's derivative, not evaluated again).
  Step advance(const TaskVector& x, const JointVector& q, const JointVector& dq, double h, double* err_norm);
  /// f(q) into fx_ and J(q) into J_, unless they already hold q's (the correction's last point is
  /// the tangent's, the tangent's the singular-value test's).
  void map_at(const JointVector& q);
  double limit_violation(const JointVector& q, int* coordinate, bool* upper) const;

  const rikc::PlanarChain& chain_;
  rikc::TaskSpace space_;
  TraceOptions options_;
  instant::DormandPrince<JointVector> stepper_;
  instant::WeightedPseudoinverse pinv_;
  TaskJacobian J_;
  JointMatrix W_;
  TaskVector fx_, e_;
  JointVector mapped_q_;  // the q of fx_ and J_ (map_at)
  bool mapped_ = false;
  /// W's Cholesky factor, computed once where W does not depend on q (rikc::constant_weight);
  /// when W is diagonal (the rigid arm's diag(rho)^2, or I), its diagonal sqrt(W_ii)
  bool constant_weight_ = false;
  bool diagonal_weight_ = false;
  Eigen::LLT<JointMatrix> weight_llt_;
  JointVector weight_root_;
};

}  // namespace bb::selfmotion
