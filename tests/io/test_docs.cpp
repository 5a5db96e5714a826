// docs/config.md is checked against the code: every YAML example in it is a complete config that
// parses, and its option tables are the option registry (io/option_registry.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "io/config.hpp"
#include "io/option_registry.hpp"
#include "io/output.hpp"
#include "rikc/thesis_models.hpp"

namespace bb::io {
namespace {

std::string read_docs() {
  std::ifstream in(std::string(BBPLAN_SOURCE_DIR) + "/docs/config.md");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Docs, EveryYamlExampleInConfigMdParses) {
  const std::string docs = read_docs();
  ASSERT_FALSE(docs.empty());
  const std::regex block("```yaml\n([\\s\\S]*?)```");
  int count = 0;
  for (auto it = std::sregex_iterator(docs.begin(), docs.end(), block); it != std::sregex_iterator(); ++it) {
    const std::string yaml = (*it)[1];
    EXPECT_NO_THROW((void)parse_config(YAML::Load(yaml), "docs/config.md example " + std::to_string(count)))
        << yaml;
    ++count;
  }
  EXPECT_GE(count, 4);
}

// The option tables of docs/config.md (sections planner, deform, bb, and multistart / dp) list
// exactly the options of the registry, each with the registry's default: the defaults are the
// structs' in-class ones, stated once in code.
TEST(Docs, OptionTablesAreTheRegistry) {
  const std::string docs = read_docs();
  std::map<std::string, std::string> documented;  // key path -> default as written
  for (const std::string section : {"planner", "deform", "bb", "multistart"}) {
    const auto at = docs.find("## `" + section + "`");
    ASSERT_NE(at, std::string::npos) << section;
    const std::string table = docs.substr(at, docs.find("\n## ", at + 1) - at);
    const std::regex row("\\| `([\\w.]+)` \\| `?([^|`]+?)`? \\|");
    for (auto it = std::sregex_iterator(table.begin(), table.end(), row); it != std::sregex_iterator(); ++it) {
      const std::string key = (*it)[1];
      const std::string path = key.find('.') == std::string::npos ? section + "." + key : key;
      EXPECT_TRUE(documented.emplace(path, (*it)[2]).second) << path << " is documented twice";
    }
  }
  for (const auto& o : option_registry()) {
    const auto d = documented.find(o.path());
    ASSERT_NE(d, documented.end()) << "docs/config.md does not document " << o.path();
    const auto value = o.value(Config{});
    if (value.is_number()) EXPECT_DOUBLE_EQ(std::stod(d->second), value.get<double>()) << o.path();
    else EXPECT_EQ(d->second, o.default_text()) << o.path();
    documented.erase(d);
  }
  for (const auto& [path, value] : documented) ADD_FAILURE() << "docs/config.md documents " << path << ", which is no option";
}

// Every option reads back what it writes: its default, written as YAML, parses to the default.
TEST(Docs, EveryOptionReadsItsOwnDefault) {
  for (const auto& o : option_registry()) {
    const auto value = o.value(Config{});
    YAML::Node n = YAML::Load(value.is_null() ? "none" : value.dump());
    Config c;
    c.chain = rikc::three_r_vsa(false);
    o.read(ConfigNode(n, o.path()), c);
    EXPECT_EQ(o.value(c), value) << o.path();
    EXPECT_FALSE(o.doc.empty()) << o.path();
  }
  EXPECT_EQ(options_in("bb").size(), 21u);
  EXPECT_THROW((void)option("bb.no_such_key"), InvalidInput);
}

// A run's summary records what it resolved: the config's value where it gave one, else the default.
TEST(Docs, ResolvedOptionsAreTheConfigsOrTheDefaults) {
  const Config c = parse_config(YAML::Load(R"(
robot: {links: [0.4, 0.33, 0.27]}
task: {space: particle_planar, motion: {type: linear, start: [0.6, 0.2], end: [0.3, 0.25]}}
bb: {bound_window: 2, time_budget: 30}
deform: {boundary: periodic}
)"), "test");
  const auto r = resolved_options(c);
  EXPECT_EQ(r["bb"]["bound_window"], 2);
  EXPECT_EQ(r["bb"]["time_budget"], 30.0);
  EXPECT_EQ(r["deform"]["boundary"], "periodic");
  EXPECT_EQ(r["bb"]["prime_upper_bound"], global::SolveOptions{}.prime_upper_bound);
  EXPECT_TRUE(r["multistart"]["time_budget"].is_null());  // none
  EXPECT_EQ(r["planner"]["criterion"], "actuator");
}

}  // namespace
}  // namespace bb::io
