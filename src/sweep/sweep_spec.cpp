#include "sweep/sweep_spec.hpp"

#include <cmath>
#include <fstream>
#include <set>

#include "core/error.hpp"

namespace bb::sweep {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& where, const std::string& what) { throw InvalidInput(where + ": " + what); }

void allow(const YAML::Node& map, const std::string& where, const std::set<std::string>& keys) {
  if (!map.IsMap()) fail(where, "expected a mapping");
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) fail(where, "a key that is not a plain name");
    const auto key = kv.first.as<std::string>();
    if (!keys.count(key)) {
      std::string list;
      for (const auto& k : keys) list += (list.empty() ? "" : ", ") + k;
      fail(where.empty() ? key : where + "." + key, "unknown key (known keys here: " + list + ")");
    }
  }
}

double positive(const YAML::Node& n, const std::string& where) {
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(where, "expected a number of seconds");
  }
  if (!(v > 0.0) || !std::isfinite(v)) fail(where, "expected a positive number of seconds");
  return v;
}

double number(const YAML::Node& n, const std::string& where) {
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(where, "expected a number");
  }
  if (!std::isfinite(v)) fail(where, "expected a finite number");
  return v;
}

int integer(const YAML::Node& n, const std::string& where, int lo, int hi) {
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(where, "expected a whole number");
  }
  if (!(v >= lo && v <= hi) || v != std::floor(v))
    fail(where, "expected a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(v);
}

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

MethodSpec parse_method(const YAML::Node& m, const std::string& where) {
  static const std::set<std::string> commands{"solve", "multistart", "dp", "instantaneous"};
  MethodSpec out;
  YAML::Node options;
  if (m.IsScalar()) {
    out.command = m.Scalar();
  } else if (m.IsMap() && m.size() == 1) {
    const auto kv = *m.begin();
    if (!kv.first.IsScalar()) fail(where, "expected a command name as key");
    out.command = kv.first.Scalar();
    options = kv.second;
    if (!options.IsNull() && !options.IsMap()) fail(where + "." + out.command, "expected a mapping of options");
  } else {
    fail(where, "expected a command (solve, multistart, dp, instantaneous) or {command: {options}}");
  }
  if (!commands.count(out.command)) fail(where, "'" + out.command + "' is not a sweep method (solve, multistart, dp, instantaneous)");
  out.label = out.command;
  std::string args;
  if (options && options.IsMap()) {
    for (const auto& kv : options) {
      if (!kv.first.IsScalar()) fail(where + "." + out.command, "a key that is not a plain name");
      const std::string key = kv.first.Scalar();
      const std::string at = where + "." + out.command + "." + key;
      if (key.find('.') != std::string::npos) {  // a config override of this method's runs
        out.overrides.emplace_back(key, kv.second);
      } else if (key == "seeds" && out.command == "multistart") {
        out.flags.emplace_back("--seeds", std::to_string(integer(kv.second, at, 1, 1000000)));
      } else if (key == "threads" && out.command == "solve") {
        out.flags.emplace_back("--threads", std::to_string(integer(kv.second, at, 0, 1024)));
      } else if (key == "time_budget" && out.command != "instantaneous") {
        out.time_budget = positive(kv.second, at);
        out.flags.emplace_back("--time-budget", scalar_text(kv.second));
      } else {
        fail(at, "unknown option of " + out.command +
                     " (seeds for multistart, threads for solve, time_budget, or a config key path such as bb.bound_window)");
      }
      args += (args.empty() ? "" : ",") + key + "=" + scalar_text(kv.second);
    }
  }
  if (!args.empty()) out.label += "(" + args + ")";
  return out;
}

void parse_axes(const YAML::Node& axes, SweepSpec& spec) {
  if (!axes.IsMap()) fail("axes", "expected a mapping of config key paths to lists of values");
  int group = 0;
  std::set<std::string> seen;
  auto add = [&](const std::string& key, const YAML::Node& values, int zip, const std::string& where) {
    if (key.empty() || key.front() == '.' || key.back() == '.') fail(where, "expected a config key path such as bb.bound_window");
    if (!values.IsSequence() || values.size() == 0) fail(where, "expected a non-empty list of values");
    if (!seen.insert(key).second) fail(where, "the key is varied twice");
    Axis a{key, {}, zip};
    for (const auto& v : values) a.values.push_back(v);
    spec.axes.push_back(std::move(a));
  };
  for (const auto& kv : axes) {
    if (!kv.first.IsScalar()) fail("axes", "a key that is not a plain name");
    const std::string key = kv.first.Scalar();
    if (key != "zip") {
      add(key, kv.second, -1, "axes." + key);
      continue;
    }
    if (!kv.second.IsSequence()) fail("axes.zip", "expected a list of mappings, each of keys varied together");
    for (size_t g = 0; g < kv.second.size(); ++g) {
      const auto& m = kv.second[g];
      const std::string where = "axes.zip[" + std::to_string(g) + "]";
      if (!m.IsMap() || m.size() == 0) fail(where, "expected a mapping of keys varied together");
      size_t length = 0;
      for (const auto& zkv : m) {
        if (!zkv.first.IsScalar()) fail(where, "a key that is not a plain name");
        const std::string zkey = zkv.first.Scalar();
        add(zkey, zkv.second, group, where + "." + zkey);
        if (length == 0) length = zkv.second.size();
        if (zkv.second.size() != length) fail(where + "." + zkey, "zipped lists must have the same length (" + std::to_string(length) + ")");
      }
      ++group;
    }
  }
}

}  // namespace

void set_key(YAML::Node& config, const std::string& key, const YAML::Node& value) {
  // split "a.b[2].c" into names and indices
  YAML::Node node = config;
  std::string part;
  std::vector<std::string> parts;
  for (char c : key) {
    if (c == '.') {
      parts.push_back(part);
      part.clear();
    } else {
      part += c;
    }
  }
  parts.push_back(part);
  for (size_t i = 0; i < parts.size(); ++i) {
    std::string name = parts[i];
    std::optional<size_t> index;
    if (const auto open = name.find('['); open != std::string::npos) {
      if (name.back() != ']') throw InvalidInput(key + ": expected name[index]");
      const std::string digits = name.substr(open + 1, name.size() - open - 2);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos)
        throw InvalidInput(key + ": '" + digits + "' is not a list index");
      index = std::stoul(digits);
      name = name.substr(0, open);
    }
    if (name.empty()) throw InvalidInput(key + ": an empty name in the key path");
    if (!node.IsMap() && !node.IsNull()) throw InvalidInput(key + ": '" + name + "' is below a value that is not a mapping");
    const bool last = i + 1 == parts.size();
    YAML::Node child = node[name];
    if (index) {
      if (!child.IsSequence() || *index >= child.size())
        throw InvalidInput(key + ": '" + name + "' has no item " + std::to_string(*index));
      if (last) {
        child[*index] = YAML::Clone(value);
        return;
      }
      node.reset(child[*index]);
      continue;
    }
    if (last) {
      node[name] = YAML::Clone(value);
      return;
    }
    if (!child.IsDefined() || child.IsNull()) node[name] = YAML::Node(YAML::NodeType::Map);
    YAML::Node next = node[name];
    node.reset(next);
  }
}

SweepSpec load_sweep(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InvalidInput(path.string() + ": is a folder, not a sweep file");
  std::ifstream in(path);
  if (!in) throw InvalidInput(path.string() + ": cannot open the sweep file");
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw InvalidInput(path.string() + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw InvalidInput(path.string() + ": expected a mapping with keys base, axes, tasks, methods, repeats");
  allow(root, "", {"base", "axes", "tasks", "methods", "repeats", "grace_seconds", "run_timeout", "name", "description"});
  SweepSpec spec;
  spec.source = fs::absolute(path);
  const fs::path dir = spec.source.parent_path();
  if (const auto base = root["base"]) {
    auto add = [&](const YAML::Node& b, const std::string& where) {
      if (!b.IsScalar() || b.Scalar().empty()) fail(where, "expected the path of an experiment config");
      fs::path p = b.Scalar();
      if (p.is_relative()) p = dir / p;
      p = p.lexically_normal();
      if (!fs::is_regular_file(p, ec)) fail(where, "'" + b.Scalar() + "' is not a file (relative paths start at the sweep file's folder)");
      spec.bases.push_back(p);
    };
    if (base.IsSequence()) {
      for (size_t i = 0; i < base.size(); ++i) add(base[i], "base[" + std::to_string(i) + "]");
      if (base.size() == 0) fail("base", "expected at least one config");
    } else {
      add(base, "base");
    }
  }
  if (const auto tasks = root["tasks"]) {
    allow(tasks, "tasks", {"family", "crossings", "count", "seed", "ends", "dwell", "aspect_ratio"});
    TaskFamilySpec t;
    if (tasks["family"]) {
      if (!tasks["family"].IsScalar()) fail("tasks.family", "expected ch3_crossings or ch4_crank");
      t.family = tasks["family"].Scalar();
    }
    const auto k = tasks["crossings"];
    if (!k) {
      if (t.family != "ch4_crank") fail("tasks.crossings", "required key is missing (a list of crossing counts)");
    } else if (k.IsScalar()) t.crossings.push_back(integer(k, "tasks.crossings", 2, 48));
    else if (k.IsSequence())
      for (size_t i = 0; i < k.size(); ++i) t.crossings.push_back(integer(k[i], "tasks.crossings[" + std::to_string(i) + "]", 2, 48));
    else fail("tasks.crossings", "expected a list of crossing counts");
    if (tasks["count"]) t.count = integer(tasks["count"], "tasks.count", 1, 10000);
    if (tasks["seed"]) t.seed = static_cast<std::uint64_t>(integer(tasks["seed"], "tasks.seed", 0, 2147483647));
    if (tasks["ends"]) {
      if (!tasks["ends"].IsScalar()) fail("tasks.ends", "expected free, fixed or periodic");
      t.ends = tasks["ends"].Scalar();
    }
    if (tasks["dwell"]) {
      try {
        t.dwell = tasks["dwell"].as<bool>();
      } catch (const YAML::Exception&) {
        fail("tasks.dwell", "expected true or false");
      }
    }
    if (const auto a = tasks["aspect_ratio"]) {
      if (t.family != "ch4_crank") fail("tasks.aspect_ratio", "only the ch4_crank family has an aspect ratio");
      if (!a.IsSequence() || a.size() != 2) fail("tasks.aspect_ratio", "expected [lo, hi]");
      t.aspect_ratio_min = number(a[0], "tasks.aspect_ratio[0]");
      t.aspect_ratio_max = number(a[1], "tasks.aspect_ratio[1]");
    }
    validate(t);
    spec.tasks = t;
  }
  if (spec.bases.empty() && !spec.tasks) fail(path.string(), "give `base` (experiment configs) or `tasks` (a task family), or both");
  if (const auto axes = root["axes"]) parse_axes(axes, spec);
  const auto methods = root["methods"];
  if (!methods || !methods.IsSequence() || methods.size() == 0) fail("methods", "expected a list of commands (solve, multistart, dp, instantaneous)");
  std::set<std::string> labels;
  for (size_t i = 0; i < methods.size(); ++i) {
    auto m = parse_method(methods[i], "methods[" + std::to_string(i) + "]");
    if (!labels.insert(m.label).second) fail("methods[" + std::to_string(i) + "]", "'" + m.label + "' is listed twice");
    spec.methods.push_back(std::move(m));
  }
  if (root["repeats"]) spec.repeats = integer(root["repeats"], "repeats", 1, 1000);
  if (root["grace_seconds"]) spec.grace_seconds = positive(root["grace_seconds"], "grace_seconds");
  if (root["run_timeout"]) spec.run_timeout = positive(root["run_timeout"], "run_timeout");
  return spec;
}

}  // namespace bb::sweep
