// bbplan sweep SWEEP.yaml --out DIR [--jobs N]: every run of a sweep (docs/sweeps.md) as a child
// process of this executable, N at a time, or distributed over MPI ranks under mpirun; resumable
// (a run with a record is not run again) and safe to kill (records and results.csv are written
// atomically, a run in flight has no record and is redone).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <set>
#include <fstream>
#include <mutex>
#include <thread>

#include "cli_common.hpp"
#include "commands.hpp"
#include "core/error.hpp"
#include "io/output.hpp"
#include "sweep/results_table.hpp"
#include "sweep/sweep_plan.hpp"
#include "sweep_mpi.hpp"

extern char** environ;

namespace bb::app {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

std::atomic<bool> g_sweep_interrupted{false};
extern "C" void on_sweep_interrupt(int) { g_sweep_interrupted.store(true); }

fs::path self_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw InvalidInput("sweep: cannot find the bbplan executable (/proc/self/exe): " + ec.message());
  return p;
}

std::string last_line(const fs::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

std::optional<json> read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  auto j = json::parse(in, nullptr, false);
  if (j.is_discarded()) return std::nullopt;
  return j;
}

}  // namespace

sweep::RunRecord execute_run(const fs::path& exe, const fs::path& dir, const sweep::Run& run, double grace_seconds,
                             std::optional<double> run_timeout, const std::atomic<bool>& interrupted) {
  const fs::path run_dir = dir / "runs" / run.id;
  fs::create_directories(run_dir);
  io::write_file_atomically(run_dir / "config.yaml", run.config_yaml);
  const fs::path out = run_dir / "out";
  std::vector<std::string> args{exe.string(), run.method->command, (run_dir / "config.yaml").string(), "--out", out.string()};
  if (run.method->command != "instantaneous") args.emplace_back("--quiet");
  for (const auto& [flag, value] : run.method->flags) args.push_back(flag), args.push_back(value);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string err = (run_dir / "stderr.txt").string();
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const auto t0 = Clock::now();
  const int spawned = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  sweep::RunRecord r;
  if (spawned != 0) {
    r.status = "failed";
    r.error = "sweep: the run could not be started: " + std::string(std::strerror(spawned));
    return r;
  }
  // killed when still going grace_seconds after its budget (or after run_timeout without one)
  double limit = std::numeric_limits<double>::infinity();
  if (run.method->time_budget) limit = *run.method->time_budget + grace_seconds;
  if (run_timeout) limit = std::min(limit, *run_timeout);
  int status = 0;
  bool killed = false;
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!killed && (seconds > limit || interrupted.load())) {
      kill(pid, interrupted.load() ? SIGINT : SIGKILL);
      killed = !interrupted.load();
      if (interrupted.load()) {  // Ctrl-C: let it stop by itself, then report it as unfinished
        waitpid(pid, &status, 0);
        break;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (auto s = read_json(out / "summary.json"); s && r.exit_code >= 0 && r.exit_code != 2 && r.exit_code != 1) r.summary = *s;
  if (killed) {
    r.status = "timeout";
    r.error = "killed after " + std::to_string(static_cast<int>(r.seconds)) + " s (its budget plus grace_seconds, or run_timeout)";
  } else if (WIFSIGNALED(status)) {
    r.status = "failed";
    r.error = "ended by signal " + std::to_string(WTERMSIG(status)) + ": " + last_line(err);
  } else if (r.exit_code == 0) {
    r.status = "ok";
  } else if (r.exit_code == 3 && r.summary.is_object() &&
             ((r.summary.contains("stop_reason") && r.summary["stop_reason"] == "time budget") ||
              (r.summary.contains("terminated") && r.summary["terminated"] == true))) {
    r.status = "timeout";
    r.error = last_line(err);
  } else {
    r.status = "failed";
    r.error = last_line(err);
  }
  return r;
}

namespace {

struct SweepState {
  fs::path dir;
  std::vector<sweep::Run> runs;
  std::vector<std::optional<json>> records;
  std::vector<std::string> axis_keys;
  int finished_now = 0, to_run = 0;
  Clock::time_point start = Clock::now();
  bool quiet = false;
  std::mutex mutex;

  void write_results() {
    io::write_file_atomically(dir / "results.csv", sweep::results_csv(runs, records, axis_keys));
  }
  // a finished run: its record, then results.csv, both atomically; one progress line
  void finish(size_t i, const sweep::RunRecord& rec) {
    const std::lock_guard lock(mutex);
    json j = sweep::record_json(runs[i], rec);
    io::write_file_atomically(dir / "runs" / runs[i].id / "record.json", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
    records[i] = std::move(j);
    write_results();
    ++finished_now;
    if (quiet) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    const double eta = elapsed / finished_now * (to_run - finished_now);
    std::string axes;
    for (const auto& [k, v] : runs[i].axis_values) axes += " " + k + "=" + v;
    std::string best;
    if ((*records[i])["best_cost"].is_number()) best = ", best cost " + std::to_string((*records[i])["best_cost"].get<double>());
    std::fprintf(stderr, "bbplan sweep: [%d/%d, ETA %.0f s] %s %s %s%s: %s%s, %.1f s%s%s\n", finished_now, to_run, eta,
                 runs[i].id.c_str(), runs[i].method->label.c_str(), runs[i].task.c_str(), axes.c_str(), rec.status.c_str(),
                 best.c_str(), rec.seconds, rec.error.empty() ? "" : ": ", rec.error.c_str());
  }
};

// The sweep folder: new, empty or an earlier sweep's (with sweep.json); never a run folder of
// another command or the user's.
void check_sweep_folder(const fs::path& dir) {
  if (dir.empty()) throw InvalidInput("--out: expected a folder, got an empty name");
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw InvalidInput("--out: '" + dir.string() + "' exists and is not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw InvalidInput("--out: cannot create the folder '" + dir.string() + "': " + ec.message());
  if (access(dir.c_str(), W_OK) != 0) throw InvalidInput("--out: cannot write into the folder '" + dir.string() + "'");
  if (fs::exists(dir / "sweep.json")) return;
  for (const auto& e : fs::directory_iterator(dir, ec))
    throw InvalidInput("--out: '" + dir.string() + "' holds '" + e.path().filename().string() +
                       "' and is not an earlier sweep's folder (no sweep.json): give a new or empty folder");
}

}  // namespace

int run_sweep(const std::string& sweep_path, const std::string& out_dir, std::optional<int> jobs, bool quiet) {
  if (jobs && *jobs < 0) throw InvalidInput("--jobs: expected 0 (every core) or more processes, got " + std::to_string(*jobs));
  const SweepMpi mpi = sweep_mpi_init();
  const bool coordinator = mpi.rank == 0;
  sweep::SweepSpec spec = sweep::load_sweep(sweep_path);
  const auto runs = sweep::plan_runs(spec);
  {
    std::set<std::string> ids;
    for (const auto& r : runs)
      if (!ids.insert(r.id).second)
        throw InvalidInput("sweep: two runs resolve to the same config and method (" + r.task + ", " + r.method->label +
                           "): vary something or drop a duplicate base");
  }
  const fs::path dir = fs::absolute(out_dir).lexically_normal();
  const fs::path exe = self_executable();
  if (!coordinator) return sweep_mpi_worker(mpi, exe, dir, runs, spec.grace_seconds, spec.run_timeout, g_sweep_interrupted);

  check_sweep_folder(dir);
  SweepState st;
  st.dir = dir;
  st.runs = runs;
  st.quiet = quiet;
  st.records.resize(runs.size());
  for (const auto& a : spec.axes) st.axis_keys.push_back(a.key);
  json plan = json::array();
  std::vector<size_t> pending;
  for (size_t i = 0; i < runs.size(); ++i) {
    plan.push_back({{"id", runs[i].id}, {"method", runs[i].method->label}, {"task", runs[i].task}});
    if (auto rec = read_json(dir / "runs" / runs[i].id / "record.json"); rec && rec->contains("status")) st.records[i] = *rec;
    else pending.push_back(i);
  }
  io::write_file_atomically(dir / "sweep.json",
                            json{{"sweep_file", fs::absolute(sweep_path).string()}, {"version", io::version()},
                                 {"git_revision", io::git_revision()}, {"runs", plan}}.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  st.write_results();
  st.to_run = static_cast<int>(pending.size());
  if (!quiet)
    std::fprintf(stderr, "bbplan sweep: %zu runs, %zu done before, %zu to run -> %s\n", runs.size(), runs.size() - pending.size(),
                 pending.size(), dir.c_str());
  std::signal(SIGINT, on_sweep_interrupt);
  if (mpi.size > 1) {
    sweep_mpi_coordinate(mpi, pending, [&](size_t i, const sweep::RunRecord& r) { st.finish(i, r); }, g_sweep_interrupted);
  } else {
    const int n = std::max(1, std::min<int>(static_cast<int>(pending.size()),
                                            jobs && *jobs > 0 ? *jobs : static_cast<int>(std::thread::hardware_concurrency())));
    std::atomic<size_t> next{0};
    auto work = [&] {
      for (size_t k = next++; k < pending.size() && !g_sweep_interrupted.load(); k = next++) {
        const size_t i = pending[k];
        const auto rec = execute_run(exe, dir, runs[i], spec.grace_seconds, spec.run_timeout, g_sweep_interrupted);
        if (g_sweep_interrupted.load()) break;  // stopped by Ctrl-C: no record, the next sweep redoes it
        st.finish(i, rec);
      }
    };
    std::vector<std::jthread> pool;
    for (int t = 1; t < n; ++t) pool.emplace_back(work);
    work();
  }
  int ok = 0, failed = 0, timeout = 0, missing = 0;
  for (const auto& r : st.records) {
    if (!r) ++missing;
    else if ((*r)["status"] == "ok") ++ok;
    else if ((*r)["status"] == "timeout") ++timeout;
    else ++failed;
  }
  std::fprintf(stderr, "bbplan sweep: %d ok, %d failed, %d timeout, %d pending -> %s/results.csv\n", ok, failed, timeout, missing,
               dir.c_str());
  sweep_mpi_finalize(mpi);
  if (g_sweep_interrupted.load()) return 130;
  return 0;
}

int run_sweep_status(const std::string& out_dir) {
  const fs::path dir = out_dir;
  const auto plan = read_json(dir / "sweep.json");
  if (!plan || !(*plan).contains("runs")) throw InvalidInput("--status: '" + out_dir + "' is not a sweep folder (no readable sweep.json)");
  int ok = 0, failed = 0, timeout = 0, pending = 0;
  for (const auto& r : (*plan)["runs"]) {
    const auto rec = read_json(dir / "runs" / r["id"].get<std::string>() / "record.json");
    if (!rec || !rec->contains("status")) ++pending;
    else if ((*rec)["status"] == "ok") ++ok;
    else if ((*rec)["status"] == "timeout") ++timeout;
    else ++failed;
  }
  std::printf("%d done (%d ok, %d failed, %d timeout), %d pending, of %zu runs\n", ok + failed + timeout, ok, failed, timeout, pending,
              (*plan)["runs"].size());
  return 0;
}

}  // namespace bb::app
