#pragma once
// The bi-directional instantaneous planner (Sec. 3.5, (3.9)-(3.11)): a forward path from (t_A, q_A)
// and a backward path from (t_B, q_B) grown together over tau in [0, (t_B - t_A) / 2] (docs/errata.md
// §5), each following the task with the weighted pseudoinverse plus s(tau) times the null-space
// projection of the preferred velocity qdot_N = (q_b - q_a) / ((t_B - t_A) - 2 tau) (3.10) that
// steers them together; s rises from 0 to 1 with zero slope at both ends (a cubic smoothstep).
// Joint limits are not enforced here: a half that leaves them ends the connection with a message.
#include <string>
#include <vector>

#include "core/termination.hpp"
#include "instant/dormand_prince.hpp"
#include "instant/instantaneous_planner.hpp"
#include "instant/weighted_pseudoinverse.hpp"

namespace bb::instant {

struct BidirectionalOptions {
  rikc::Criterion criterion = rikc::Criterion::kActuatorVelocity;
  double max_step = 5e-3;             ///< largest step in tau
  double initial_step = 1e-4;
  double min_step = 1e-12;
  double relative_tolerance = 1e-9;
  double absolute_tolerance = 1e-11;
  double newton_tolerance = 1e-12;
  int max_newton_iterations = 8;
  double meet_tolerance = 1e-6;       ///< the halves met if |q_b - q_a| at the middle time is below this
  /// (3.10) is singular at the middle: the coupled integration stops this fraction of the half
  /// interval short of it, and one Euler step covers the rest (its error is second order there)
  double end_fraction = 1e-4;
  int max_steps = 1000000;
  void validate() const;
};

/// How a connection ended; only kMet joins the two configurations.
enum class ConnectStatus {
  kMet,            ///< the halves met within meet_tolerance
  kMissed,         ///< they reached the middle time apart
  kLeftLimits,     ///< a half left the joint or compliance limits
  kStepFailed,     ///< no step above the minimum kept the error within tolerance
  kMaxSteps,       ///< connect.max_steps ran out
  kEndOffTask,     ///< an end configuration misses its task point by more than 1e-6
  kEndSingular,    ///< an end configuration cannot be corrected onto the task (singular)
  kTerminated,     ///< the termination condition stopped it
};
[[nodiscard]] const char* to_string(ConnectStatus status);

struct BidirectionalResult {
  ConnectStatus status = ConnectStatus::kMissed;
  bool met = false;            ///< status == kMet: the two halves ended at the same configuration
  double gap = 0.0;            ///< |q_b - q_a| at the middle time
  double t_meet = 0.0;         ///< (t_A + t_B) / 2
  double max_task_error = 0.0;
  double cost = 0.0;           ///< (3.2) over the joined path
  std::vector<PathSample> samples;  ///< the joined path (3.11), t increasing
  std::string message;
};

class BidirectionalPlanner {
 public:
  /// Keeps references to the chain and the task.
  BidirectionalPlanner(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task, BidirectionalOptions options);

  /// The joined path from (t_A, q_A) to (t_B, q_B), t_A < t_B; ends that miss the task by more
  /// than 1e-6 or are singular are statuses (kEndOffTask, kEndSingular), so are `stop`'s. Throws
  /// bb::InvalidInput for times out of order or configurations of the wrong size.
  [[nodiscard]] BidirectionalResult connect(double t_A, const JointVector& q_A, double t_B, const JointVector& q_B,
                                            const TerminationCondition& stop = {});
  /// Through an intermediate configuration (Sec. 3.5.2): connect A to the via point, then to B.
  [[nodiscard]] BidirectionalResult connect_via(double t_A, const JointVector& q_A, double t_via, const JointVector& q_via,
                                                double t_B, const JointVector& q_B);

 private:
  using Pair = BoundedVector<2 * kMaxJointCoordinates>;
  bool half_velocity(double t, const JointVector& q, double sign, const JointVector& preferred, JointVector& u,
                     double& rate);
  bool correct(double t, JointVector& q);
  PathSample sample(double t, const JointVector& q, double rate);
  double task_error(double t, const JointVector& q);

  const rikc::PlanarChain& chain_;
  const rikc::TaskManipulationPath& task_;
  BidirectionalOptions options_;
  DormandPrince<Pair> stepper_;
  WeightedPseudoinverse pinv_;
  TaskJacobian J_;
  JointMatrix W_;
  TaskVector x_, xt_, xdot_, e_;
};

}  // namespace bb::instant
