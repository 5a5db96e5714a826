#pragma once
// The Ch. 2 runs of the thesis built in code: chain, task, printed start and criterion
// (the same as experiments/ch2_*.yaml, which the CLI tests run).
#include <numbers>
#include <string>
#include <vector>

#include "instant/instantaneous_planner.hpp"
#include "instant/start_projection.hpp"
#include "rikc/thesis_models.hpp"

namespace bb::testing {

struct ThesisRun {
  std::string name;
  rikc::PlanarChain chain;
  rikc::TaskManipulationPath task;
  JointVector printed_start;
  rikc::Criterion criterion;
};

inline JointVector joint_vector(const std::vector<double>& v) {
  JointVector q(static_cast<Eigen::Index>(v.size()));
  for (size_t i = 0; i < v.size(); ++i) q[static_cast<Eigen::Index>(i)] = v[i];
  return q;
}

inline std::vector<ThesisRun> chapter2_runs() {
  constexpr double d = std::numbers::pi / 180;
  const auto five = joint_vector({62.7 * d, -137 * d, -46.0 * d, -68.4 * d, -82.7 * d, 4.85, 0.654, 0.337, 3.76, 0.396});
  using rikc::Criterion;
  using rikc::TaskKind;
  return {
      {"ch2_3r_vsa_push", rikc::three_r_vsa(true), rikc::block_sliding_task(),
       joint_vector({106 * d, -149 * d, 42.9 * d, 0.187, 0.0676, 5.86}), Criterion::kActuatorVelocity},
      {"ch2_3r_vsa_pull", rikc::three_r_vsa(true), rikc::block_sliding_task(),
       joint_vector({77.3 * d, -121 * d, -136 * d, 0.111, 0.0840, 7.16}), Criterion::kActuatorVelocity},
      {"ch2_5r_particle_actuator", rikc::five_r_vsa(), rikc::five_r_task(TaskKind::kParticlePlanar), five,
       Criterion::kActuatorVelocity},
      {"ch2_5r_general_actuator", rikc::five_r_vsa(), rikc::five_r_task(TaskKind::kGeneralPlanar), five,
       Criterion::kActuatorVelocity},
      {"ch2_5r_general_joint", rikc::five_r_vsa(), rikc::five_r_task(TaskKind::kGeneralPlanar), five,
       Criterion::kJointVelocity},
  };
}

inline instant::InstantaneousResult plan(const ThesisRun& run, instant::InstantaneousOptions options = {}) {
  options.criterion = run.criterion;
  const auto start = instant::project_onto_task(run.chain, run.task, options.t_start, run.printed_start);
  instant::InstantaneousPlanner planner(run.chain, run.task, options);
  return planner.plan(start.q);
}

}  // namespace bb::testing
