#pragma once
// The command line's RunControl: progress events rendered on stderr (one line each, with the
// count and an ETA where the total is known), a time budget, and Ctrl-C (SIGINT) as a cancel flag
// so that a long command stops and writes its labelled partial result instead of dying.
#include <optional>

#include "core/run_control.hpp"

namespace bb::app {

/// budget: seconds (none: no deadline); quiet: no progress lines.
[[nodiscard]] RunControl command_line_control(std::optional<double> budget, bool quiet);

}  // namespace bb::app
