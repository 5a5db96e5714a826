#include "run_control.hpp"

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <string>

namespace bb::app {
namespace {

std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the SIGINT flag must be safe to set in a signal handler");

extern "C" void on_interrupt(int) { g_interrupted.store(true); }

void render(const ProgressEvent& e) {
  std::string counts;
  if (std::isfinite(e.total) && e.total > 0) {
    char buf[96];
    const double rate = e.done > 0 ? e.elapsed / e.done : 0.0;  // seconds per unit, from the start of the operation
    if (e.done > 0 && e.done < e.total)
      std::snprintf(buf, sizeof buf, " [%.0f/%.0f, ETA %.0f s]", e.done, e.total, rate * (e.total - e.done));
    else
      std::snprintf(buf, sizeof buf, " [%.0f/%.0f]", e.done, e.total);
    counts = buf;
  }
  std::fprintf(stderr, "bbplan %s: [%7.1f s] %s: %s%s\n", e.operation.c_str(), e.elapsed, e.stage.c_str(), e.detail.c_str(),
               counts.c_str());
}

}  // namespace

RunControl command_line_control(std::optional<double> budget, bool quiet) {
  std::signal(SIGINT, on_interrupt);
  RunControl c{TerminationCondition::on_cancel(&g_interrupted), quiet ? ProgressCallback{} : ProgressCallback(render)};
  if (budget) c.stop = c.stop.within(*budget);
  return c;
}

}  // namespace bb::app
