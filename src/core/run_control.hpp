#pragma once
// What a caller hands every long operation: when to stop and where to report. Both optional: a
// default RunControl never stops and reports nothing.
#include <utility>

#include "core/progress.hpp"
#include "core/termination.hpp"

namespace bb {

struct RunControl {
  TerminationCondition stop;   ///< polled by every long loop; stopping yields a labelled partial result
  ProgressCallback progress;   ///< receives the operation's progress events (none: silent)

  void report(ProgressEvent event) const {
    if (progress) progress(std::move(event));
  }
  /// The same control with the deadline brought forward to `seconds` from now (a budget of the
  /// operation's own options; infinity keeps it).
  [[nodiscard]] RunControl within(double seconds) const { return {stop.within(seconds), progress}; }
};

}  // namespace bb
