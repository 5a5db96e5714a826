#pragma once
// Shared by the fuzz targets. The documented errors (bb::InvalidInput, io::ConfigError, and
// std::invalid_argument from io::evaluate_expression) are normal outcomes and are caught in each
// target; any other exception is left uncaught, so that std::terminate aborts at the throw site and
// libFuzzer reports it as a crash with that stack, as it does a sanitizer report or a signal.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "io/config.hpp"

namespace bb::fuzz {

/// A broken invariant: the message, then abort (a crash to libFuzzer).
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "bbplan fuzz finding: %s\n", what.c_str());
  std::abort();
}

/// The readers take a file name: the input is written to one file per process (fork mode runs
/// several processes at once), in TMPDIR.
inline const std::string& input_file(const char* suffix) {
  static const std::string path = [&] {
    const char* tmp = std::getenv("TMPDIR");
    return std::string(tmp && *tmp ? tmp : "/tmp") + "/bbplan-fuzz-" + std::to_string(::getpid()) + suffix;
  }();
  return path;
}

inline const std::string& write_input(const uint8_t* data, size_t size, const char* suffix) {
  const std::string& path = input_file(suffix);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) finding("cannot write the input file " + path);
  return path;
}

/// A config of the source tree (a chain for the readers that need one).
inline io::Config experiment(const char* name) {
  return io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/" + name);
}

/// The chains the number and path readers are fuzzed on: a rigid 3R (Ch. 3) and a 3R-VSA (Ch. 2).
inline const rikc::PlanarChain& rigid_chain() {
  static const rikc::PlanarChain chain = *experiment("ch3_task1.yaml").chain;
  return chain;
}
inline const rikc::PlanarChain& vsa_chain() {
  static const rikc::PlanarChain chain = *experiment("ch2_3r_vsa_push.yaml").chain;
  return chain;
}

}  // namespace bb::fuzz
