#pragma once
// Revolute angles: one wrapping for the whole toolkit.
#include <cmath>
#include <numbers>

namespace bb {

inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// The angle a wrapped into (-pi, pi].
[[nodiscard]] inline double wrap_angle(double a) {
  // already wrapped: remainder(a, 2 pi) is a itself there (|a| <= pi, the quotient rounds to 0);
  // the test spares the libm call, 7% of a four-crossing solve's samples (DP's inner loop)
  if (a > -std::numbers::pi && a <= std::numbers::pi) return a;
  a = std::remainder(a, kTwoPi);  // [-pi, pi]
  return a <= -std::numbers::pi ? a + kTwoPi : a;
}

/// a modulo period, in [0, period) (period > 0), e.g. a position on a closed self-motion path.
[[nodiscard]] inline double wrap_to_period(double a, double period) {
  double r = std::fmod(a, period);
  if (r < 0.0) r += period;
  return r < period ? r : 0.0;
}

/// The whole turns 2 pi k nearest to a (k an integer).
[[nodiscard]] inline double whole_turns(double a) { return kTwoPi * std::round(a / kTwoPi); }

}  // namespace bb
