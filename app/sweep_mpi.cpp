#include "sweep_mpi.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.hpp"

#ifdef BBPLAN_HAVE_MPI
// Every call goes to MPI's profiling names (PMPI_*): the sequential MUMPS that Debian's Ipopt links
// defines stub MPI_Init, MPI_Comm_rank and MPI_Finalize (rank 0 always) that would shadow Open MPI's.
#include <mpi.h>
#endif

namespace bb::app {
namespace {

int launcher_size() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_NTASKS"})
    if (const char* v = std::getenv(var)) return std::atoi(v);
  return std::getenv("PMIX_RANK") ? 2 : 1;
}

#ifdef BBPLAN_HAVE_MPI
constexpr int kTagWork = 1, kTagResult = 2;

nlohmann::json to_json(size_t index, const sweep::RunRecord& r) {
  return {{"index", index}, {"status", r.status}, {"error", r.error}, {"seconds", r.seconds}, {"exit_code", r.exit_code},
          {"summary", r.summary}};
}
#endif

}  // namespace

SweepMpi sweep_mpi_init() {
  const int launched = launcher_size();
#ifdef BBPLAN_HAVE_MPI
  if (launched <= 1 && !std::getenv("OMPI_COMM_WORLD_SIZE")) return {};
  int provided = 0;
  PMPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  SweepMpi m;
  m.initialised = true;
  PMPI_Comm_rank(MPI_COMM_WORLD, &m.rank);
  PMPI_Comm_size(MPI_COMM_WORLD, &m.size);
  return m;
#else
  if (launched > 1)
    throw InvalidInput("sweep: started by an MPI launcher with " + std::to_string(launched) +
                       " ranks, but this bbplan was built without MPI (install libopenmpi-dev and rebuild)");
  return {};
#endif
}

void sweep_mpi_coordinate([[maybe_unused]] const SweepMpi& mpi, [[maybe_unused]] const std::vector<size_t>& pending,
                          [[maybe_unused]] const std::function<void(size_t, const sweep::RunRecord&)>& finish,
                          [[maybe_unused]] const std::atomic<bool>& interrupted) {
#ifdef BBPLAN_HAVE_MPI
  size_t next = 0;
  int busy = 0;
  auto send = [&](int worker) {
    long index = -1;
    if (next < pending.size() && !interrupted.load()) index = static_cast<long>(pending[next++]), ++busy;
    PMPI_Send(&index, 1, MPI_LONG, worker, kTagWork, MPI_COMM_WORLD);
  };
  for (int w = 1; w < mpi.size; ++w) send(w);  // every worker gets a run, or the stop (-1)
  while (busy > 0) {  // dynamic scheduling: the rank that finishes takes the next run
    MPI_Status status;
    PMPI_Probe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &status);
    int length = 0;
    PMPI_Get_count(&status, MPI_CHAR, &length);
    std::string text(static_cast<size_t>(length), '\0');
    PMPI_Recv(text.data(), length, MPI_CHAR, status.MPI_SOURCE, kTagResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    --busy;
    const auto j = nlohmann::json::parse(text);
    if (!j["interrupted"].get<bool>()) {
      sweep::RunRecord r{j["status"], j["error"], j["seconds"], j["exit_code"], j["summary"]};
      finish(j["index"].get<size_t>(), r);
    }
    send(status.MPI_SOURCE);
  }
#endif
}

int sweep_mpi_worker([[maybe_unused]] const SweepMpi& mpi, [[maybe_unused]] const std::filesystem::path& exe,
                     [[maybe_unused]] const std::filesystem::path& dir, [[maybe_unused]] const std::vector<sweep::Run>& runs,
                     [[maybe_unused]] double grace_seconds, [[maybe_unused]] std::optional<double> run_timeout,
                     [[maybe_unused]] const std::atomic<bool>& interrupted) {
#ifdef BBPLAN_HAVE_MPI
  for (;;) {
    long index = -1;
    PMPI_Recv(&index, 1, MPI_LONG, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (index < 0) break;
    const auto rec = execute_run(exe, dir, runs[static_cast<size_t>(index)], grace_seconds, run_timeout, interrupted);
    auto j = to_json(static_cast<size_t>(index), rec);
    j["interrupted"] = interrupted.load();
    const std::string text = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    PMPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, kTagResult, MPI_COMM_WORLD);
  }
  PMPI_Finalize();
#endif
  return 0;
}

void sweep_mpi_finalize([[maybe_unused]] const SweepMpi& mpi) {
#ifdef BBPLAN_HAVE_MPI
  if (mpi.initialised) PMPI_Finalize();
#endif
}

}  // namespace bb::app
