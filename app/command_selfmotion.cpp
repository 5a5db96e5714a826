// bbplan selfmotion CONFIG --t T --q q1,... --out DIR: the self-motion path through a configuration
// at task time T (Sec. 3.4.4), traced both ways in the W-metric of planner.criterion.
#include <cstdio>

#include "cli_common.hpp"
#include "commands.hpp"
#include "self_motion_output.hpp"
#include "selfmotion/self_motion_tracer.hpp"

namespace bb::app {

int run_selfmotion(const std::string& config_path, double t, const std::string& q_text, const std::string& out_dir,
                   double max_arc_length) {
  const io::Config config = io::load_config(config_path);
  if (!(t >= 0.0 && t <= 1.0)) throw InvalidInput("--t: expected a time in [0, 1], got " + std::to_string(t));
  if (!(max_arc_length > 0.0)) throw InvalidInput("--max-arc-length: expected a positive length");
  const auto& chain = *config.chain;
  const JointVector q = parse_configuration(q_text, chain, "--q");
  const auto projection = instant::project_onto_task(chain, *config.task, t, q, config.projection);
  TaskVector x;
  config.task->evaluate(t, x);
  selfmotion::TraceOptions options;
  options.criterion = config.planner.criterion;
  options.max_arc_length = max_arc_length;
  selfmotion::SelfMotionTracer tracer(chain, config.task->space(), options);
  const selfmotion::SelfMotionPath path = tracer.trace(x, projection.q);
  nlohmann::json summary = self_motion_json(chain, config.task->space(), x, path);
  summary["t"] = t;
  summary["start_projection"] = {{"distance", projection.distance}, {"q", vector_json(projection.q)}};
  summary["criterion"] = config.planner.criterion == rikc::Criterion::kJointVelocity ? "joint" : "actuator";
  add_provenance(summary, config, config_path);
  write_outputs(out_dir, summary, {{"selfmotion.csv", self_motion_csv(chain, path)}});
  std::fprintf(stderr, "bbplan: self-motion at t = %.6g: %s, length %.9g (%s / %s) -> %s\n", t,
               path.closed() ? "closed" : "open", path.length(), selfmotion::to_string(path.lower_stop().reason),
               selfmotion::to_string(path.upper_stop().reason), out_dir.c_str());
  return 0;
}

}  // namespace bb::app
