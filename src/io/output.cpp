#include "io/output.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include "io/config_node.hpp"
#include "io/option_registry.hpp"
#include "rikc/forward_map.hpp"

#ifndef BBPLAN_VERSION
#define BBPLAN_VERSION "unknown"
#endif

namespace bb::io {

const char* version() { return BBPLAN_VERSION; }
const char* git_revision() { return BBPLAN_GIT_REVISION; }

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  namespace fs = std::filesystem;
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  std::random_device rd;
  const fs::path tmp = path.parent_path() / ("." + path.filename().string() + ".tmp" + std::to_string(rd()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InvalidInput("output: cannot write " + tmp.string());
    out << content;
    out.flush();
    if (!out) {
      fs::remove(tmp);
      throw InvalidInput("output: writing " + tmp.string() + " failed");
    }
  }
  fs::rename(tmp, path);
}

namespace {

namespace fs = std::filesystem;

// The staging folders of runs into `dir`: `.NAME.bbplan-stage-PID` beside it.
std::string stage_prefix(const fs::path& dir) { return "." + dir.filename().string() + ".bbplan-stage-"; }

fs::path normalised(const fs::path& dir) {
  fs::path p = fs::absolute(dir).lexically_normal();
  if (!p.has_filename()) p = p.parent_path();  // "out/" names the folder "out"
  return p;
}

// The files of the earlier run in dir (summary.json and the files it lists), or nullopt when the
// summary is missing or not a bbplan summary.
std::optional<std::vector<std::string>> run_files(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  if (!in) return std::nullopt;
  const auto j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("files") || !j["files"].is_array()) return std::nullopt;
  std::vector<std::string> out{"summary.json"};
  for (const auto& f : j["files"])
    if (f.is_string()) out.push_back(f.get<std::string>());
  return out;
}

// A file that an earlier version's atomic write left behind: `.NAME.tmpDIGITS`.
bool is_stale_temporary(const std::string& name) {
  const auto at = name.rfind(".tmp");
  return name.size() > 5 && name[0] == '.' && at != std::string::npos && at > 0 &&
         name.find_first_not_of("0123456789", at + 4) == std::string::npos;
}

void remove_stale_stages(const fs::path& dir) {
  std::error_code ec;
  const auto prefix = stage_prefix(dir);
  for (const auto& e : fs::directory_iterator(dir.parent_path(), ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (pid > 0 && pid != static_cast<long>(::getpid()) && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
      fs::remove_all(e.path(), ec);
  }
}

}  // namespace

void check_run_folder(const fs::path& out) {
  if (out.empty()) throw InvalidInput("--out: expected a folder, got an empty name");
  const fs::path dir = normalised(out);
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InvalidInput("--out: '" + out.string() + "' exists and is not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw InvalidInput("--out: cannot create the folder '" + out.string() + "': " + ec.message());
  if (::access(dir.parent_path().c_str(), W_OK) != 0 || ::access(dir.c_str(), W_OK) != 0)
    throw InvalidInput("--out: cannot write into the folder '" + out.string() + "' or beside it (a run is staged there)");
  remove_stale_stages(dir);
  const auto files = run_files(dir);
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const bool ours = e.is_regular_file() && ((files && std::find(files->begin(), files->end(), name) != files->end()) ||
                                              is_stale_temporary(name));
    if (!ours)
      throw InvalidInput("--out: '" + out.string() + "' holds '" + name +
                         "', which is not a file of an earlier bbplan run: give a new or empty folder");
  }
  if (ec) throw InvalidInput("--out: cannot read the folder '" + out.string() + "': " + ec.message());
}

void write_run_folder(const fs::path& out, const std::vector<std::pair<std::string, std::string>>& files) {
  const fs::path dir = normalised(out);
  const fs::path stage = dir.parent_path() / (stage_prefix(dir) + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(stage, ec);
  fs::create_directory(stage, ec);
  if (ec) throw InvalidInput("--out: cannot create the staging folder '" + stage.string() + "': " + ec.message());
  try {
    for (const auto& [name, content] : files) write_file_atomically(stage / name, content);
  } catch (...) {  // exception boundary: nothing of this run stays behind
    fs::remove_all(stage, ec);
    throw;
  }
  fs::create_directories(dir, ec);
  // one atomic exchange; where the file system cannot exchange, two renames (a kill between them
  // leaves dir missing and both runs complete in hidden folders beside it)
  if (::renameat2(AT_FDCWD, stage.c_str(), AT_FDCWD, dir.c_str(), RENAME_EXCHANGE) != 0) {
    const fs::path old = stage.string() + "-old";
    fs::rename(dir, old);
    fs::rename(stage, dir);
    fs::remove_all(old, ec);
    return;
  }
  fs::remove_all(stage, ec);  // now the earlier run's files
}

void check_finite(const nlohmann::json& value, const std::string& where) {
  if (value.is_number_float() && !std::isfinite(value.get<double>()))
    throw InvalidInput("output: refusing to write a non-finite number at " + (where.empty() ? "/" : where));
  if (value.is_object())
    for (auto it = value.begin(); it != value.end(); ++it) check_finite(it.value(), where + "/" + it.key());
  if (value.is_array())
    for (size_t i = 0; i < value.size(); ++i) check_finite(value[i], where + "/" + std::to_string(i));
}

std::string path_csv(const rikc::PlanarChain& chain, const rikc::TaskSpace& space,
                     const std::vector<instant::PathSample>& samples) {
  const int n = chain.joint_coordinates();
  const int m = space.dim();
  std::ostringstream out;
  out.precision(17);
  out << "t";
  for (int i = 0; i < n; ++i) out << ',' << chain.coordinate_name(i);
  for (int i = 0; i < n; ++i) out << ",phi" << (chain.has_vsa() ? (i < n / 2 ? "p" : "c") : "")
                                  << (chain.has_vsa() ? i % (n / 2) + 1 : i + 1);
  for (int i = 0; i < m; ++i) out << ",f_" << space.coordinate_name(i);
  out << ",cond,cost_rate\n";
  TaskVector x;
  for (const auto& s : samples) {
    auto put = [&](double v, const char* what) {
      if (!std::isfinite(v))
        throw InvalidInput(std::string("output: refusing to write a non-finite ") + what + " at t = " + std::to_string(s.t));
      out << v;
    };
    put(s.t, "time");
    for (int i = 0; i < n; ++i) out << ',', put(s.q[i], "joint coordinate");
    for (int i = 0; i < n; ++i) out << ',', put(s.phi[i], "actuator coordinate");
    rikc::forward_map(chain, space, s.q, x);
    for (int i = 0; i < m; ++i) out << ',', put(x[i], "task coordinate");
    out << ',', put(s.condition, "condition number");
    out << ',', put(s.cost_rate, "cost rate");
    out << '\n';
  }
  return out.str();
}

nlohmann::json instantaneous_summary(const rikc::PlanarChain& chain, const instant::InstantaneousResult& result,
                                     const instant::StartProjection& projection) {
  using nlohmann::json;
  json events = json::array();
  for (const auto& e : result.events)
    events.push_back({{"t", e.t},
                      {"kind", e.kind == instant::LimitEvent::Kind::kSaturate ? "saturate" : "release"},
                      {"coordinate", chain.coordinate_name(e.coordinate)},
                      {"limit", e.upper ? "upper" : "lower"}});
  double max_cond = 0.0;
  for (const auto& s : result.samples) max_cond = std::max(max_cond, s.condition);
  json start_q = json::array();
  for (int i = 0; i < projection.q.size(); ++i) start_q.push_back(projection.q[i]);
  return json{{"status", result.completed() ? "completed" : "terminated"},
              {"reason", instant::to_string(result.reason)},
              {"message", result.message},
              {"t_end", result.t_end},
              {"max_task_error", result.max_task_error},
              {"cost", result.cost},
              {"events", events},
              {"max_condition", max_cond},
              {"samples", result.samples.size()},
              {"accepted_steps", result.accepted_steps},
              {"rejected_steps", result.rejected_steps},
              {"start_projection",
               {{"distance", projection.distance},
                {"initial_task_error", projection.initial_task_error},
                {"iterations", projection.iterations},
                {"q", start_q}}},
              {"version", version()}};
}

}  // namespace bb::io

namespace bb::io {

nlohmann::json planner_options_json(const rikc::PlanarChain& chain, const instant::InstantaneousOptions& o) {
  Config c;  // the registry writes every planner option (io/option_registry.hpp)
  c.chain = chain;
  c.planner = o;
  return resolved_options(c)["planner"];
}

nlohmann::json yaml_to_json(const YAML::Node& node) {
  using nlohmann::json;
  if (!node || node.IsNull()) return nullptr;
  if (node.IsScalar()) {
    const auto& s = node.Scalar();
    if (!s.empty()) {  // a number when the whole scalar is one (strtod: no exception on text)
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(s.c_str(), &end);
      if (end == s.c_str() + s.size() && errno != ERANGE && std::isfinite(v)) return v;
    }
    if (s == "true") return true;
    if (s == "false") return false;
    return s;
  }
  if (node.IsSequence()) {
    json a = json::array();
    for (const auto& e : node) a.push_back(yaml_to_json(e));
    return a;
  }
  json o = json::object();
  for (const auto& kv : node) o[kv.first.as<std::string>()] = yaml_to_json(kv.second);
  return o;
}

}  // namespace bb::io
