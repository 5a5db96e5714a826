// bbplan eval CONFIG --q ... [--t T]: the maps at one configuration, for users checking a model.
#include <iostream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "rikc/actuator_map.hpp"
#include "rikc/forward_map.hpp"

namespace bb::app {

int run_eval(const std::string& config_path, const std::string& q_text, const std::optional<double>& t) {
  const io::Config config = io::load_config(config_path);
  const auto& chain = *config.chain;
  const auto& task = *config.task;
  const JointVector q = parse_configuration(q_text, chain, "--q");
  TaskVector x;
  TaskJacobian J;
  rikc::forward_map(chain, task.space(), q, x, &J);
  JointVector phi;
  JointMatrix J_phi, W;
  rikc::actuator_map(chain, q, phi);
  rikc::actuator_jacobian(chain, q, J_phi);
  rikc::weighting_matrix(chain, config.planner.criterion, q, W);
  nlohmann::json out{{"f", vector_json(x)}, {"J", matrix_json(J)}, {"h", vector_json(phi)}, {"J_phi", matrix_json(J_phi)},
                     {"W", matrix_json(W)}};
  if (t) {
    if (!(*t >= 0.0 && *t <= 1.0)) throw InvalidInput("--t: expected a time in [0, 1], got " + std::to_string(*t));
    TaskVector xt, xdot;
    task.evaluate(*t, xt, &xdot);
    out["t"] = *t;
    out["x"] = vector_json(xt);
    out["xdot"] = vector_json(xdot);
  }
  io::check_finite(out);
  std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  return 0;
}

}  // namespace bb::app
