#pragma once
// Progress of a long operation, reported through one callback. The library never prints: the CLI
// renders the events on stderr (a bar with rate and ETA where the total is known), a test or a
// GUI may record them.
#include <functional>
#include <limits>
#include <string>

namespace bb {

struct ProgressEvent {
  std::string operation;   ///< "solve", "multistart", "dp", "deform", ...
  std::string stage;       ///< "step 1", "steps 2-3", "step 5: priming", ...
  std::string detail;      ///< one line of what it is doing or has found
  double done = 0.0;       ///< units of work finished in this stage
  double total = std::numeric_limits<double>::quiet_NaN();  ///< units in all, NaN when unknown
  double elapsed = 0.0;    ///< seconds since the operation started
};

using ProgressCallback = std::function<void(const ProgressEvent&)>;

}  // namespace bb
