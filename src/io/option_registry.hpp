#pragma once
// The one registry of the config's options (the sections planner, deform, bb, multistart, dp):
// each option's key path, its doc line, how it is read from the YAML into the parameter structs,
// and how its value is written back. Its default is the value it writes from a default Config, so
// the in-class defaults of the structs are the only defaults. Parsing, the resolved options in
// every summary.json, `bbplan COMMAND --help` and the check of docs/config.md all come from here.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/config.hpp"

namespace bb::io {

struct Option {
  std::string section;  ///< "planner", "deform", "bb", "multistart" or "dp"
  std::string key;      ///< the key within the section
  std::string doc;      ///< one line: what it sets
  std::function<void(const ConfigNode& value, Config& config)> read;  ///< throws ConfigError naming the key
  std::function<nlohmann::json(const Config& config)> value;          ///< null for "none" (an infinite budget)
  [[nodiscard]] std::string path() const { return section + "." + key; }
  /// The default as docs/config.md and --help write it: "none", true/false, a number or a name.
  [[nodiscard]] std::string default_text() const;
};

/// Every option, in the order of docs/config.md.
[[nodiscard]] const std::vector<Option>& option_registry();
/// The options of one section, in order.
[[nodiscard]] std::vector<const Option*> options_in(const std::string& section);
/// The option with this key path ("bb.bound_window"); throws bb::InvalidInput for an unknown one.
[[nodiscard]] const Option& option(const std::string& path);

/// Reads a section's mapping into config: unknown keys are an error listing the known ones.
void read_section(const ConfigNode& node, const std::string& section, Config& config);
/// Every option's value in config, {"planner": {...}, "deform": {...}, ...}: what a run resolved.
[[nodiscard]] nlohmann::json resolved_options(const Config& config);
/// The help text of the sections a command reads: one line per option, key path, default, doc.
[[nodiscard]] std::string options_help(const std::vector<std::string>& sections);

}  // namespace bb::io
