#pragma once
// The sweep's runs over MPI ranks (`mpirun -np N bbplan sweep ...`, or srun under Slurm): rank 0
// coordinates (hands the next pending run to the first rank that is free, records every result and
// writes results.csv), ranks 1..N-1 run one run at a time. Without MPI in the build, or without a
// launcher, the sweep is one process and runs --jobs children locally.
#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include "sweep/results_table.hpp"
#include "sweep/sweep_plan.hpp"

namespace bb::app {

struct SweepMpi {
  int rank = 0;
  int size = 1;
  bool initialised = false;
};

/// One run as a child process of `exe` into dir/runs/ID (config.yaml, out/, stderr.txt); killed
/// when still going grace_seconds after its time budget, or after run_timeout.
[[nodiscard]] sweep::RunRecord execute_run(const std::filesystem::path& exe, const std::filesystem::path& dir, const sweep::Run& run,
                                           double grace_seconds, std::optional<double> run_timeout,
                                           const std::atomic<bool>& interrupted);

/// MPI_Init when the build has MPI and a launcher started this process (OMPI_COMM_WORLD_SIZE,
/// PMI_SIZE or PMIX_RANK set); else rank 0 of 1. Throws bb::InvalidInput when started by a launcher
/// with more than one rank but built without MPI.
[[nodiscard]] SweepMpi sweep_mpi_init();
void sweep_mpi_coordinate(const SweepMpi& mpi, const std::vector<size_t>& pending,
                          const std::function<void(size_t, const sweep::RunRecord&)>& finish, const std::atomic<bool>& interrupted);
int sweep_mpi_worker(const SweepMpi& mpi, const std::filesystem::path& exe, const std::filesystem::path& dir,
                     const std::vector<sweep::Run>& runs, double grace_seconds, std::optional<double> run_timeout,
                     const std::atomic<bool>& interrupted);
void sweep_mpi_finalize(const SweepMpi& mpi);

}  // namespace bb::app
