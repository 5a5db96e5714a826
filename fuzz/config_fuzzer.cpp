// Fuzz target (a): a config file. io::load_config reads it (YAML syntax, then every key and value:
// robot, task, start, end and the option sections), and what every command then does with a config
// it loaded: the resolved options and the config as JSON for summary.json (io::resolved_options,
// io::yaml_to_json, io::check_finite, as app::add_provenance does) and the problem
// (io::make_problem: the end conditions, projecting the fixed ends onto the task).
// Normal outcome: the config is accepted, or bb::InvalidInput / io::ConfigError (exit code 2 of
// bbplan). A finding: any other exception, a crash, a sanitizer report.
#include <cstddef>
#include <cstdint>

#include "fuzz_common.hpp"
#include "io/option_registry.hpp"
#include "io/output.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = bb::fuzz::write_input(data, size, ".yaml");
  try {
    const bb::io::Config config = bb::io::load_config(path);
    nlohmann::json summary;
    summary["config"] = bb::io::yaml_to_json(config.raw);
    summary["options"] = bb::io::resolved_options(config);
    (void)summary.dump();
    bb::io::check_finite(summary);
    (void)bb::io::make_problem(config);
  } catch (const bb::InvalidInput&) {  // io::ConfigError is one
  }
  return 0;
}
