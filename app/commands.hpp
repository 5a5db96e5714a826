#pragma once
// The bbplan commands. Each returns the process exit code (0: done; 3: no path found, which the
// summary records); bad input throws bb::InvalidInput (exit 2).
#include <optional>
#include <string>

#include "rikc/end_conditions.hpp"

#include "io/config.hpp"

namespace bb::app {

int run_instantaneous(const std::string& config_path, const std::string& out_dir);
int run_eval(const std::string& config_path, const std::string& q_text, const std::optional<double>& t);
int run_selfmotion(const std::string& config_path, double t, const std::string& q_text, const std::string& out_dir,
                   double max_arc_length);
int run_connect(const std::string& config_path, const std::string& from, const std::string& to,
                const std::optional<std::string>& via, const std::string& out_dir);
int run_surface(const std::string& config_path, const std::string& out_dir, int times, int samples, int seeds);
int run_manifolds(const std::string& config_path, const std::string& out_dir, int times, int psi_samples, int class_times);
int run_deform(const std::string& config_path, const std::string& initial_path, const std::string& out_dir,
               std::optional<double> time_budget);
int run_boundary(const std::string& config_path, const std::string& out_dir, std::optional<double> t, int seeds);

int run_roadmap(const std::string& config_path, const std::string& out_dir, std::optional<double> time_budget);
int run_solve(const std::string& config_path, const std::string& out_dir, std::optional<double> time_budget,
              std::optional<int> threads, bool quiet, bool every_class = false);
int run_multistart(const std::string& config_path, const std::string& out_dir, std::optional<int> seeds,
                   std::optional<double> time_budget, bool quiet);
/// A 3R-VSA on a compliance task: `solve` runs the Ch. 4 route solve (command_rikc_solve.cpp).
bool is_rikc_solve(const io::Config& config);
/// The ends of a 3R-VSA compliance task's solve and baselines: the fixed configurations projected
/// onto the task where deform.boundary holds an end (a missing one named), none for free or periodic.
rikc::EndConditions rikc_ends(const io::Config& config);
int run_rikc_solve(const io::Config& config, const std::string& config_path, const std::string& out_dir,
                   std::optional<double> time_budget, std::optional<int> threads, bool quiet, bool every_class);
int run_dp(const std::string& config_path, const std::string& out_dir, std::optional<double> time_budget, bool quiet);
int run_sweep(const std::string& sweep_path, const std::string& out_dir, std::optional<int> jobs, bool quiet);
int run_sweep_status(const std::string& out_dir);

}  // namespace bb::app
