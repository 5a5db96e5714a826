#pragma once
// Instantaneous resolution (2.2) of a task manipulation path: the weighted-pseudoinverse velocity
// (2.6) with SNS for joint and compliance limits (2.35), integrated with an adaptive embedded
// Runge-Kutta step (Dormand-Prince 5(4)) and a Newton-Raphson correction so that the task error
// |f(q) - x(t)| (the square root of (2.34)) stays below a tolerance at every stored sample.
// Saturations and releases of limits are located in time by step halving.
#include <string>
#include <vector>

#include "core/termination.hpp"
#include "instant/dormand_prince.hpp"
#include "instant/sns.hpp"
#include "rikc/actuator_map.hpp"
#include "rikc/planar_chain.hpp"
#include "rikc/task_manipulation_path.hpp"

namespace bb::instant {

struct PreSaturation {
  int coordinate = 0;  ///< index into q
  bool upper = false;  ///< held at its upper (true) or lower limit
};

struct InstantaneousOptions {
  rikc::Criterion criterion = rikc::Criterion::kActuatorVelocity;
  double t_start = 0.0;               ///< the start time; q0 realises x(t_start)
  double t_stop = 1.0;                ///< t_stop < t_start plans backward in time
  double max_step = 5e-3;             ///< largest step in t
  double initial_step = 1e-4;
  double min_step = 1e-12;            ///< below this the path terminates (step underflow)
  double relative_tolerance = 1e-9;   ///< Runge-Kutta local error control on q
  double absolute_tolerance = 1e-11;
  double task_tolerance = 1e-8;       ///< |f(q) - x(t)| at every stored sample
  double newton_tolerance = 1e-12;    ///< target of the Newton correction (max-norm)
  int max_newton_iterations = 8;
  double event_tolerance = 1e-7;      ///< limit saturations and releases located to this time
  double max_condition = 1e8;         ///< cond(J) beyond which the path terminates as singular
  double rank_tolerance = 1e-10;      ///< relative singular-value threshold for rank(J S)
  int max_steps = 1000000;
  std::vector<PreSaturation> presaturated;  ///< held at their limits throughout (Sec. 4.4.1)

  /// Throws bb::InvalidInput naming the offending option.
  void validate() const;
};

enum class TerminationReason {
  kCompleted,             ///< reached t_stop
  kNoAdmissibleVelocity,  ///< rank(J S) < m: no velocity within the limits advances the task
  kSingular,              ///< cond(J) exceeded max_condition: the path runs into a singularity
  kStepUnderflow,         ///< no step above min_step keeps the error within tolerance
  kMaxSteps,
  kTerminated,            ///< the caller's TerminationCondition stopped it (a budget or a cancel)
};
[[nodiscard]] const char* to_string(TerminationReason reason);

struct LimitEvent {
  enum class Kind { kSaturate, kRelease };
  double t = 0.0;
  Kind kind = Kind::kSaturate;
  int coordinate = 0;
  bool upper = false;  ///< at the upper (true) or lower limit
};

struct PathSample {
  double t = 0.0;
  JointVector q;          ///< joint configuration
  JointVector phi;        ///< actuator configuration h(q)
  double condition = 0.0; ///< cond(J)
  double cost_rate = 0.0; ///< G_inst = 1/2 qdot^T W qdot at the sample
  CoordinateMask saturated = 0;  ///< coordinates saturated on the step that arrived here
};

struct InstantaneousResult {
  TerminationReason reason = TerminationReason::kCompleted;
  std::string message;        ///< one line: why the path ended
  double t_end = 0.0;
  std::vector<PathSample> samples;
  double cost = 0.0;          ///< (3.2) with the criterion's W, integrated with the path
  double max_task_error = 0.0;
  std::vector<LimitEvent> events;
  int accepted_steps = 0;
  int rejected_steps = 0;
  [[nodiscard]] bool completed() const { return reason == TerminationReason::kCompleted; }
};

class InstantaneousPlanner {
 public:
  /// Keeps references to the chain and the task: they must outlive the planner.
  InstantaneousPlanner(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                       InstantaneousOptions options);

  /// Plans from q0, which must realise x(t_start) within 1e-6 (see project_onto_task) and lie within
  /// the limits; throws bb::InvalidInput otherwise. A singular q0 (cond(J) above max_condition) is a
  /// kSingular result with the start as its only sample. `stop` is polled every step: stopped, the
  /// path so far is a kTerminated result.
  [[nodiscard]] InstantaneousResult plan(const JointVector& q0, const TerminationCondition& stop = {});

  /// One admissible velocity dq/dt at (t, q) for a step of length h (the SNS with bounds (2.9)).
  /// The kernel of every step; allocation free.
  SnsResult admissible_velocity(double t, const JointVector& q, double h, JointVector& qdot);

  [[nodiscard]] const InstantaneousOptions& options() const { return options_; }

 private:
  struct Velocity;
  bool velocity(double t, const JointVector& q, CoordinateMask saturated, const JointVector& fixed, JointVector& u,
                double& cost_rate);
  [[nodiscard]] bool compliances_positive(const JointVector& q) const;
  bool correct(double t, JointVector& q, CoordinateMask saturated);
  double task_error(double t, const JointVector& q);
  double condition(const JointVector& q);

  const rikc::PlanarChain& chain_;
  const rikc::TaskManipulationPath& task_;
  InstantaneousOptions options_;
  double direction_ = 1.0;
  CoordinateMask presaturated_ = 0;
  JointVector lower_limit_, upper_limit_;

  // workspace (no allocation per step)
  using Stepper = DormandPrince<JointVector>;
  Stepper stepper_;
  SnsSolver sns_;
  TaskJacobian J_;
  JointMatrix W_;
  TaskVector x_, xt_, xdot_, e_;
  JointVector lower_, upper_, zero_, fixed_, delta_;
};

}  // namespace bb::instant
