#pragma once
// Wall-clock seconds for the timings the results report (seconds per step, per seed).
#include <chrono>

namespace bb {

/// Seconds from `start` to now on the steady clock.
[[nodiscard]] inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace bb
