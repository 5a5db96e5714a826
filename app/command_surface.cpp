// bbplan surface CONFIG --out DIR: the feasible solution space sampled over (t, self-motion
// parameter): at each of N times every feasible self-motion path, sampled uniformly in arc length
// (the pictures of Figs. 3.11-3.13 and 4.10b-4.11b).
#include <cstdio>
#include <sstream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "self_motion_output.hpp"
#include "selfmotion/manifold_search.hpp"

namespace bb::app {

int run_surface(const std::string& config_path, const std::string& out_dir, int times, int samples, int seeds) {
  const io::Config config = io::load_config(config_path);
  if (times < 2) throw InvalidInput("--times: expected at least 2, got " + std::to_string(times));
  if (samples < 2) throw InvalidInput("--samples: expected at least 2, got " + std::to_string(samples));
  // size limits (issue 12: --times 1e9 ran for ever): a surface of at most 10^7 samples, ~1 GB of output
  if (times > 100000) throw InvalidInput("--times: expected at most 100000, got " + std::to_string(times));
  if (samples > 100000) throw InvalidInput("--samples: expected at most 100000, got " + std::to_string(samples));
  if (static_cast<long long>(times) * samples > 10000000)
    throw InvalidInput("--times x --samples: expected at most 10^7 samples, got " + std::to_string(static_cast<long long>(times) * samples));
  if (seeds < 1) throw InvalidInput("--seeds: expected at least 1, got " + std::to_string(seeds));
  const auto& chain = *config.chain;
  selfmotion::TraceOptions options;
  options.criterion = config.planner.criterion;
  selfmotion::SelfMotionTracer tracer(chain, config.task->space(), options);
  selfmotion::ManifoldSearchOptions search;
  search.seeds = seeds;
  std::ostringstream csv;
  csv.precision(12);
  csv << "t,path,closed,s,psi";
  for (int i = 0; i < chain.joint_coordinates(); ++i) csv << ',' << chain.coordinate_name(i);
  csv << '\n';
  nlohmann::json per_time = nlohmann::json::array();
  for (int k = 0; k < times; ++k) {
    const double t = static_cast<double>(k) / (times - 1);
    TaskVector x;
    config.task->evaluate(t, x);
    const auto paths = selfmotion::find_self_motion_paths(tracer, x, search);
    nlohmann::json lengths = nlohmann::json::array();
    for (size_t p = 0; p < paths.size(); ++p) {
      const auto& path = paths[p];
      lengths.push_back(path.length());
      for (int j = 0; j < samples; ++j) {
        const double s = path.closed() ? static_cast<double>(j) / samples : static_cast<double>(j) / (samples - 1);
        const double psi = path.lower_bound() + s * path.length();
        const JointVector q = path.configuration(psi);
        csv << t << ',' << p << ',' << (path.closed() ? 1 : 0) << ',' << s << ',' << psi;
        for (int i = 0; i < q.size(); ++i) csv << ',' << q[i];
        csv << '\n';
      }
    }
    per_time.push_back({{"t", t}, {"paths", paths.size()}, {"lengths", lengths}});
  }
  nlohmann::json summary{{"times", times}, {"samples_per_path", samples}, {"seeds", seeds}, {"per_time", per_time}};
  add_provenance(summary, config, config_path);
  write_outputs(out_dir, summary, {{"surface.csv", csv.str()}});
  std::fprintf(stderr, "bbplan: solution surface at %d times -> %s\n", times, out_dir.c_str());
  return 0;
}

}  // namespace bb::app
