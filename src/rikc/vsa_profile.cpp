#include "rikc/vsa_profile.hpp"

#include <string>

#include "rikc/types.hpp"

namespace bb::rikc {

void VsaProfile::validate() const {
  auto fail = [](const std::string& what) { throw InvalidInput("vsa: " + what); };
  if (!(c0 > 0.0) || !std::isfinite(c0)) fail("c0 must be a positive number, got " + std::to_string(c0));
  if (!(xi > 0.0) || !std::isfinite(xi)) fail("xi must be a positive number, got " + std::to_string(xi));
  if (!(compliance_min > 0.0) || !(compliance_max > compliance_min) || !std::isfinite(compliance_max))
    fail("compliance limits must satisfy 0 < compliance_min < compliance_max, got [" +
         std::to_string(compliance_min) + ", " + std::to_string(compliance_max) + "]");
}

}  // namespace bb::rikc
