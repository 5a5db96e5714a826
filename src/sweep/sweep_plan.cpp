#include "sweep/sweep_plan.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace bb::sweep {
namespace {

std::string emit(const YAML::Node& n) {
  YAML::Emitter e;
  e << n;
  return e.c_str();
}

std::string flow(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

struct Task {
  std::string name;
  int crossings = -1;
  YAML::Node config;
};

}  // namespace

std::string hash_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::vector<Run> plan_runs(const SweepSpec& spec) {
  std::vector<Task> tasks;
  for (const auto& base : spec.bases) {
    std::ifstream in(base);
    YAML::Node config;
    try {
      config = YAML::Load(in);
    } catch (const YAML::Exception& e) {
      throw InvalidInput("base: " + base.string() + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
    }
    if (!config.IsMap()) throw InvalidInput("base: " + base.string() + " is not an experiment config (a YAML mapping)");
    tasks.push_back({base.stem().string(), -1, config});
  }
  if (spec.tasks)
    for (const auto& t : generate_tasks(*spec.tasks)) tasks.push_back({t.name, t.crossings, YAML::Load(t.yaml)});

  // the axis points: zip groups and lone axes are the factors of the product
  std::vector<std::vector<size_t>> factors;  // axis indices per factor
  for (size_t i = 0; i < spec.axes.size(); ++i) {
    const int g = spec.axes[i].zip_group;
    bool placed = false;
    if (g >= 0)
      for (auto& f : factors)
        if (spec.axes[f.front()].zip_group == g) f.push_back(i), placed = true;
    if (!placed) factors.push_back({i});
  }
  std::vector<std::vector<size_t>> points{{}};  // per point: the value index of every factor
  for (const auto& f : factors) {
    std::vector<std::vector<size_t>> next;
    for (const auto& p : points)
      for (size_t v = 0; v < spec.axes[f.front()].values.size(); ++v) {
        auto q = p;
        q.push_back(v);
        next.push_back(std::move(q));
      }
    points = std::move(next);
  }

  std::vector<Run> runs;
  for (const auto& task : tasks)
    for (const auto& point : points)
      for (const auto& method : spec.methods)
        for (int r = 0; r < spec.repeats; ++r) {
          YAML::Node config = YAML::Clone(task.config);
          Run run;
          run.task = task.name;
          run.crossings = task.crossings;
          run.method = &method;
          run.repeat = r;
          for (size_t fi = 0; fi < factors.size(); ++fi)
            for (size_t ai : factors[fi]) {
              const Axis& a = spec.axes[ai];
              const YAML::Node& value = a.values[point[fi]];
              try {
                set_key(config, a.key, value);
              } catch (const InvalidInput& e) {
                throw InvalidInput("axes." + a.key + ": cannot be set in " + task.name + ": " + e.what());
              }
              run.axis_values.emplace_back(a.key, flow(value));
            }
          for (const auto& [key, value] : method.overrides) {
            try {
              set_key(config, key, value);
            } catch (const InvalidInput& e) {
              throw InvalidInput("methods: " + method.label + ": cannot be set in " + task.name + ": " + e.what());
            }
          }
          run.config_yaml = emit(config) + "\n";
          std::string flags;
          for (const auto& [f, v] : method.flags) flags += " " + f + " " + v;
          run.id = hash_hex(run.config_yaml + "\n" + method.command + flags + "\nrepeat " + std::to_string(r));
          runs.push_back(std::move(run));
        }
  return runs;
}

}  // namespace bb::sweep
