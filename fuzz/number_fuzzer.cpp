// Fuzz target (b): the numbers of a config value and of the command line. io::evaluate_expression
// (a number or an expression with + - * / ( ) and pi; std::invalid_argument for a bad one), and the
// lists of --q and --from/--to/--via (app::parse_configuration, app::parse_timed_configuration;
// bb::InvalidInput for a bad one), on a rigid 3R chain and a 3R-VSA chain.
// Invariants checked where the input is accepted: a text that strtod reads whole is that number;
// "(" text ")" is the same value and "-(" text ")" its negation; a list has one finite value per
// joint coordinate, a time is in [0, 1].
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "cli_common.hpp"
#include "fuzz_common.hpp"

namespace {

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

void check_expression(const std::string& text) {
  double v;
  try {
    v = bb::io::evaluate_expression(text);
  } catch (const std::invalid_argument&) {  // its documented error (bb::InvalidInput is one too)
    return;
  }
  char* end = nullptr;
  const double plain = std::strtod(text.c_str(), &end);
  if (end != text.c_str() && end == text.c_str() + text.size() && !same(v, plain))
    bb::fuzz::finding("'" + text + "' evaluates to " + std::to_string(v) + ", strtod reads " + std::to_string(plain));
  try {
    const double wrapped = bb::io::evaluate_expression("(" + text + ")");
    if (!same(wrapped, v)) bb::fuzz::finding("'(" + text + ")' is not the value of '" + text + "'");
    const double negated = bb::io::evaluate_expression("-(" + text + ")");
    if (!same(negated, -v)) bb::fuzz::finding("'-(" + text + ")' is not the negation of '" + text + "'");
  } catch (const std::invalid_argument& e) {
    // one more level of parentheses may pass the nesting limit; nothing else may fail
    if (std::string(e.what()).find("nested deeper") == std::string::npos)
      bb::fuzz::finding("'(" + text + ")' is refused (" + e.what() + ") though '" + text + "' is accepted");
  }
}

void check_list(const std::string& text, const bb::rikc::PlanarChain& chain) {
  try {
    const bb::JointVector q = bb::app::parse_configuration(text, chain, "--q");
    if (q.size() != chain.joint_coordinates()) bb::fuzz::finding("--q '" + text + "': wrong size");
    for (Eigen::Index i = 0; i < q.size(); ++i)
      if (!std::isfinite(q[i])) bb::fuzz::finding("--q '" + text + "': a non-finite coordinate");
  } catch (const bb::InvalidInput&) {
  }
  try {
    const auto [t, q] = bb::app::parse_timed_configuration(text, chain, "--from");
    if (!(t >= 0.0 && t <= 1.0)) bb::fuzz::finding("--from '" + text + "': a time outside [0, 1]");
    if (q.size() != chain.joint_coordinates()) bb::fuzz::finding("--from '" + text + "': wrong size");
  } catch (const bb::InvalidInput&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)bb::fuzz::rigid_chain();
  (void)bb::fuzz::vsa_chain();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  check_expression(text);
  check_list(text, bb::fuzz::rigid_chain());
  check_list(text, bb::fuzz::vsa_chain());
  return 0;
}
