// bbplan connect CONFIG --from tA:q... --to tB:q... [--via t:q...] --out DIR: the bi-directional
// planner (Sec. 3.5) between two configurations.
#include <cstdio>

#include "cli_common.hpp"
#include "commands.hpp"
#include "instant/bidirectional_planner.hpp"

namespace bb::app {

int run_connect(const std::string& config_path, const std::string& from, const std::string& to,
                const std::optional<std::string>& via, const std::string& out_dir) {
  const io::Config config = io::load_config(config_path);
  const auto& chain = *config.chain;
  const auto& task = *config.task;
  auto [tA, qA] = parse_timed_configuration(from, chain, "--from");
  auto [tB, qB] = parse_timed_configuration(to, chain, "--to");
  if (!(tA < tB)) throw InvalidInput("--to: its time must come after --from's");
  qA = instant::project_onto_task(chain, task, tA, qA, config.projection).q;
  qB = instant::project_onto_task(chain, task, tB, qB, config.projection).q;
  instant::BidirectionalOptions options;
  options.criterion = config.planner.criterion;
  instant::BidirectionalPlanner planner(chain, task, options);
  instant::BidirectionalResult r;
  if (via) {
    auto [tv, qv] = parse_timed_configuration(*via, chain, "--via");
    if (!(tA < tv && tv < tB)) throw InvalidInput("--via: its time must lie strictly between --from's and --to's");
    qv = instant::project_onto_task(chain, task, tv, qv, config.projection).q;
    r = planner.connect_via(tA, qA, tv, qv, tB, qB);
  } else {
    r = planner.connect(tA, qA, tB, qB);
  }
  // the configurations were projected onto the task above: an end the planner refuses is singular
  if (r.status == instant::ConnectStatus::kEndOffTask || r.status == instant::ConnectStatus::kEndSingular)
    throw InvalidInput(r.message);
  nlohmann::json summary{{"met", r.met},        {"gap", r.gap},   {"t_meet", r.t_meet}, {"max_task_error", r.max_task_error},
                         {"cost", r.cost},      {"message", r.message}, {"samples", r.samples.size()},
                         {"t_from", tA},        {"t_to", tB}};
  add_provenance(summary, config, config_path);
  write_outputs(out_dir, summary, {{"path.csv", io::path_csv(chain, task.space(), r.samples)}});
  std::fprintf(stderr, "bbplan: %s, gap %.2e, cost %.6g, max task error %.2e -> %s\n", r.message.c_str(), r.gap, r.cost,
               r.max_task_error, out_dir.c_str());
  return 0;
}

}  // namespace bb::app
