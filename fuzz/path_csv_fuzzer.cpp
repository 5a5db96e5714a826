// Fuzz target (c): the joint path of `bbplan deform --initial` (io::read_path_csv), read for a rigid
// 3R chain (columns t, q1..q3) and a 3R-VSA chain (t, qp1..qp3, qc1..qc3).
// Normal outcome: a path, or io::ConfigError naming the file and row. Invariants of an accepted
// path: at least 2 samples, times increasing, every coordinate finite, one per joint coordinate.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fuzz_common.hpp"

namespace {

void read(const std::string& path, const bb::rikc::PlanarChain& chain) {
  try {
    const auto samples = bb::io::read_path_csv(path, chain);
    if (samples.size() < 2) bb::fuzz::finding("a path of fewer than 2 samples was accepted");
    for (size_t i = 0; i < samples.size(); ++i) {
      const auto& s = samples[i];
      if (!std::isfinite(s.t)) bb::fuzz::finding("a non-finite time was accepted");
      if (i > 0 && !(s.t > samples[i - 1].t)) bb::fuzz::finding("times that do not increase were accepted");
      if (s.q.size() != chain.joint_coordinates()) bb::fuzz::finding("a sample of the wrong size");
      for (Eigen::Index j = 0; j < s.q.size(); ++j)
        if (!std::isfinite(s.q[j])) bb::fuzz::finding("a non-finite coordinate was accepted");
    }
  } catch (const bb::InvalidInput&) {  // io::ConfigError is one
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)bb::fuzz::rigid_chain();
  (void)bb::fuzz::vsa_chain();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = bb::fuzz::write_input(data, size, ".csv");
  read(path, bb::fuzz::rigid_chain());
  read(path, bb::fuzz::vsa_chain());
  return 0;
}
