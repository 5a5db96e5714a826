// The config inputs that crashed a fuzz target (fuzz/regressions/config/, kept by scripts/fuzz),
// replayed in the suite (and so under the sanitizers too): each is read as the config fuzz target
// reads it (load_config, the summary's JSON, make_problem), and must end accepted or in
// bb::InvalidInput (exit code 2 of bbplan), never in another exception or a crash.
#include <gtest/gtest.h>

#include <filesystem>

#include "io/config.hpp"
#include "io/option_registry.hpp"
#include "io/output.hpp"

namespace bb::io {
namespace {

TEST(FuzzRegressions, EveryKeptConfigInputIsAcceptedOrRefusedAsInvalidInput) {
  const std::filesystem::path dir = std::filesystem::path(BBPLAN_SOURCE_DIR) / "fuzz" / "regressions" / "config";
  int replayed = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    ++replayed;
    SCOPED_TRACE(entry.path().filename().string());
    try {
      const Config config = load_config(entry.path().string());
      nlohmann::json summary;
      summary["config"] = yaml_to_json(config.raw);
      summary["options"] = resolved_options(config);
      (void)summary.dump();
      check_finite(summary);
      (void)make_problem(config);
    } catch (const InvalidInput& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "an error is one line: " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not bb::InvalidInput: " << e.what();
    }
  }
  EXPECT_GE(replayed, 1) << "fuzz/regressions/config/ holds the invalid-UTF-8 name found in session 7";
}

}  // namespace
}  // namespace bb::io
