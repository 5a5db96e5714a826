#pragma once
// The one exception of the toolkit: misuse or bad input at a public entry point. Expected outcomes
// of numerical work (a trace that hits a limit, a deformation that does not converge, a planner
// that stops on its termination condition) are statuses in the results, never exceptions.
#include <stdexcept>

namespace bb {

/// Bad input or misuse at a public entry point. The message names the value, what was expected
/// and what came.
class InvalidInput : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace bb
