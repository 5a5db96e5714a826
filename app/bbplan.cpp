// bbplan: the command line. Every bad input ends with one line "bbplan: error: ..." naming the
// offending key or value, and exit code 2.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "cli_common.hpp"
#include "commands.hpp"
#include "io/option_registry.hpp"
#include "io/output.hpp"
#include "rikc/types.hpp"

namespace {
// "(default bb.time_budget: none)": a CLI option's default is the config option's, from the registry
std::string default_of(const std::string& path) {
  return "(default " + path + ": " + bb::io::option(path).default_text() + ")";
}
}  // namespace

int main(int argc, char** argv) {
  bb::app::set_command_line(argc, argv);
  CLI::App app{"bbplan: global path planning of redundant serial manipulators with passive compliance control"};
  app.require_subcommand(1);
  app.set_version_flag("--version", bb::io::version());

  std::string config_path, out_dir, q_text, from, to;
  std::optional<std::string> via;
  std::optional<double> t_opt;
  double t = 0.0, max_arc_length = 50.0;
  int times = 41, samples = 64, seeds = 256;

  auto* inst = app.add_subcommand("instantaneous", "instantaneous resolution (Ch. 2) of the config's task");
  inst->add_option("config", config_path, "YAML config (docs/config.md)")->required();
  inst->add_option("--out", out_dir, "output folder for summary.json and path.csv")->required();

  auto* eval = app.add_subcommand("eval", "the maps f, J, h, J_phi, W at one configuration, as JSON");
  eval->add_option("config", config_path, "YAML config")->required();
  eval->add_option("--q", q_text, "joint configuration: comma-separated angles (rad) then compliances")->required();
  eval->add_option("--t", t_opt, "also the task x(t) and xdot(t) at this time");

  auto* sm = app.add_subcommand("selfmotion", "the self-motion path through a configuration (Sec. 3.4.4)");
  sm->add_option("config", config_path, "YAML config")->required();
  sm->add_option("--t", t, "task time")->required();
  sm->add_option("--q", q_text, "a configuration near the task point (projected onto it first)")->required();
  sm->add_option("--out", out_dir, "output folder for summary.json and selfmotion.csv")->required();
  sm->add_option("--max-arc-length", max_arc_length, "largest arc length traced each way (default 50)");

  auto* connect = app.add_subcommand("connect", "the bi-directional planner between two configurations (Sec. 3.5)");
  connect->add_option("config", config_path, "YAML config")->required();
  connect->add_option("--from", from, "tA:q1,q2,... the start")->required();
  connect->add_option("--to", to, "tB:q1,q2,... the end")->required();
  connect->add_option("--via", via, "t:q1,q2,... an intermediate configuration (Sec. 3.5.2)");
  connect->add_option("--out", out_dir, "output folder for summary.json and path.csv")->required();

  auto* surface = app.add_subcommand("surface", "the feasible solution space over (t, self-motion parameter)");
  surface->add_option("config", config_path, "YAML config")->required();
  surface->add_option("--out", out_dir, "output folder for summary.json and surface.csv")->required();
  surface->add_option("--times", times, "number of task times (default 41)");
  surface->add_option("--samples", samples, "samples per self-motion path (default 64)");
  surface->add_option("--seeds", seeds, "random seeds per task time for finding paths (default 256)");

  int m_times = 201, m_psi = 720, m_class_times = 501;
  auto* manifolds = app.add_subcommand("manifolds", "the RIKC self-motion manifolds of a 3R-VSA task (Sec. 4.2-4.3): alignments, coregular values, the sampled surface");
  manifolds->add_option("config", config_path, "YAML config (a 3R chain with VSAs, a particle_planar compliance task)")->required();
  manifolds->add_option("--out", out_dir, "output folder for summary.json, surface.csv and alignments.csv")->required();
  manifolds->add_option("--times", m_times, "task times of the sampled surface (default 201)");
  manifolds->add_option("--psi", m_psi, "tip orientations per elbow of the sampled surface (default 720)");
  manifolds->add_option("--class-times", m_class_times, "uniform slices of the sampled class count (default 501)");

  auto* boundary = app.add_subcommand("boundary", "feasible self-motion paths at one time and their boundary edges (Sec. 4.4)");
  boundary->add_option("config", config_path, "YAML config")->required();
  boundary->add_option("--out", out_dir, "output folder for summary.json")->required();
  boundary->add_option("--t", t_opt, "task time (default planner.t_start)");
  boundary->add_option("--seeds", seeds, "random seeds for finding paths (default 256)");

  std::string initial_path;
  std::optional<double> budget;
  auto* deform = app.add_subcommand("deform", "deform a joint path on self-motion paths into a local optimum (Sec. 3.6)");
  deform->add_option("config", config_path, "YAML config (its deform section)")->required();
  deform->add_option("--initial", initial_path, "the initial joint path, a path.csv of bbplan")->required();
  deform->add_option("--out", out_dir, "output folder for summary.json, path.csv and nodes.csv")->required();
  deform->add_option("--time-budget", budget, "seconds (default: none; stopped, the last iterate is written, status terminated)");

  std::optional<int> threads;
  std::optional<int> ms_seeds;
  bool quiet = false;
  bool every_class = false;
  auto* rm = app.add_subcommand("roadmap", "the bb-roadmap of the task (Step 1 of Sec. 3.3): coregular values, sub-tasks, classes");
  rm->add_option("config", config_path, "YAML config")->required();
  rm->add_option("--out", out_dir, "output folder for summary.json, roadmap.dot and node_paths.csv")->required();
  rm->add_option("--time-budget", budget, "seconds (default: none; stopped, only summary.json is written, exit 3)");
  auto* solve = app.add_subcommand("solve", "the bifurcation branch algorithm (Sec. 3.3): the best path over all classes");
  solve->add_option("config", config_path, "YAML config (its bb and deform sections)")->required();
  solve->add_option("--out", out_dir, "output folder for summary.json, best_path.csv and optimum_N.csv")->required();
  solve->add_option("--time-budget", budget, "seconds " + default_of("bb.time_budget"));
  solve->add_option("--threads", threads, "threads of Steps 2-3, the window bounds and Step 5's complete deformations (0: every core; the same result at any count) " + default_of("bb.threads"));
  solve->add_flag("--quiet", quiet, "no progress on stderr");
  solve->add_flag("--every-class", every_class, "a 3R-VSA compliance task (Ch. 4): deform every class, whatever its bound (every local optimum)");
  auto* ms = app.add_subcommand("multistart", "the multi-start baseline (Sec. 3.7.3)");
  ms->add_option("config", config_path, "YAML config")->required();
  ms->add_option("--seeds", ms_seeds, "equally spaced starts on the start self-motion " + default_of("multistart.seeds"));
  ms->add_option("--out", out_dir, "output folder for summary.json and best_path.csv")->required();
  ms->add_option("--time-budget", budget, "seconds " + default_of("multistart.time_budget"));
  ms->add_flag("--quiet", quiet, "no progress on stderr");
  auto* dp = app.add_subcommand("dp", "the dynamic-programming baseline over a (t, self-motion) grid, then deformed");
  dp->add_option("config", config_path, "YAML config (its dp section)")->required();
  dp->add_option("--out", out_dir, "output folder for summary.json, grid_path.csv and best_path.csv")->required();
  dp->add_option("--time-budget", budget, "seconds (default: none)");
  dp->add_flag("--quiet", quiet, "no progress on stderr");

  std::string sweep_file, status_dir;
  std::optional<int> jobs;
  auto* sw = app.add_subcommand("sweep", "a benchmark sweep (docs/sweeps.md): configs x axes x methods, resumable, local or under mpirun");
  sw->add_option("sweep", sweep_file, "sweep YAML (base, axes, tasks, methods, repeats)");
  sw->add_option("--out", out_dir, "sweep folder: runs/ID/ per run, results.csv, sweep.json");
  sw->add_option("--jobs", jobs, "runs at a time on this machine (default 0: every core; under mpirun one per rank)");
  sw->add_option("--status", status_dir, "print done / failed / pending of the sweep folder DIR and exit");
  sw->add_flag("--quiet", quiet, "no progress on stderr");

  // every command's help ends with the config options it reads, from the one registry
  using Sections = std::vector<std::string>;
  const std::vector<std::pair<CLI::App*, Sections>> reads{
      {inst, {"planner"}},   {eval, {}},          {sm, {"planner"}},
      {connect, {"planner"}}, {surface, {"planner"}}, {manifolds, {"planner"}}, {boundary, {"planner"}},
      {deform, {"planner", "deform"}}, {rm, {"planner", "deform", "bb"}}, {solve, {"planner", "deform", "bb"}},
      {ms, {"planner", "deform", "bb", "multistart"}}, {dp, {"planner", "deform", "bb", "dp"}}};
  for (const auto& [command, sections] : reads)
    if (!sections.empty()) command->footer(bb::io::options_help(sections));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // one line and exit 2, like every other bad input (CLI11's own exit codes are 100 and up); an
    // unknown command is named (CLI11 says only that a subcommand is required)
    std::string what = e.what();
    if (argc >= 2 && argv[1][0] != '-') {
      const auto commands = app.get_subcommands([](const CLI::App*) { return true; });
      if (std::none_of(commands.begin(), commands.end(), [&](const CLI::App* c) { return c->get_name() == argv[1]; }))
        what = "unknown command '" + std::string(argv[1]) + "' (bbplan --help lists them)";
    }
    std::fprintf(stderr, "bbplan: error: %s\n", what.c_str());
    return 2;
  }
  const auto run = [&]() -> int {
    try {
      if (*sw) {  // a sweep folder is not a run folder: runs/ID/out are, each written whole
        if (!status_dir.empty()) return bb::app::run_sweep_status(status_dir);
        if (sweep_file.empty()) throw bb::InvalidInput("sweep: expected a sweep file (or --status DIR)");
        if (out_dir.empty()) throw bb::InvalidInput("--out: required (the sweep folder)");
        return bb::app::run_sweep(sweep_file, out_dir, jobs, quiet);
      }
      if (!*eval) bb::app::check_output_folder(out_dir);  // every command but eval writes into --out
      if (*inst) return bb::app::run_instantaneous(config_path, out_dir);
      if (*eval) return bb::app::run_eval(config_path, q_text, t_opt);
      if (*sm) return bb::app::run_selfmotion(config_path, t, q_text, out_dir, max_arc_length);
      if (*connect) return bb::app::run_connect(config_path, from, to, via, out_dir);
      if (*surface) return bb::app::run_surface(config_path, out_dir, times, samples, seeds);
      if (*manifolds) return bb::app::run_manifolds(config_path, out_dir, m_times, m_psi, m_class_times);
      if (*boundary) return bb::app::run_boundary(config_path, out_dir, t_opt, seeds);
      if (*deform) return bb::app::run_deform(config_path, initial_path, out_dir, budget);
      if (*rm) return bb::app::run_roadmap(config_path, out_dir, budget);
      if (*solve) return bb::app::run_solve(config_path, out_dir, budget, threads, quiet, every_class);
      if (*ms) return bb::app::run_multistart(config_path, out_dir, ms_seeds, budget, quiet);
      if (*dp) return bb::app::run_dp(config_path, out_dir, budget, quiet);
    } catch (const bb::InvalidInput& e) {
      std::fprintf(stderr, "bbplan: error: %s\n", e.what());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bbplan: internal error: %s\n", e.what());
      return 1;
    }
    return 0;
  };
  const int rc = run();
  // what went to stdout (eval prints its maps there) must have arrived: a full disk or a closed
  // pipe is an error, not a silent success (issue 12: eval > /dev/full exited 0)
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::fprintf(stderr, "bbplan: error: stdout: the output could not be written (%s)\n", std::strerror(errno));
    return rc == 0 ? 2 : rc;
  }
  return rc;
}
