#pragma once
// The crank family of Sec. 4.6 (the crank variants) for tests of Ch. 4 on tasks nobody
// drew: a circle of radius 0.08-0.25 about a centre 0.3-0.65 from the base of the thesis's 3R-VSA,
// gamma log-uniform in [1, 20], the small compliance tangential.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "io/config.hpp"

namespace bb::testing {

inline io::Config random_crank(std::mt19937& rng) {
  constexpr double kPi = std::numbers::pi;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double d = 0.3 + 0.35 * u(rng), a = 2 * kPi * u(rng);
  const double radius = std::min(0.08 + 0.17 * u(rng), 0.95 * std::min(d - 0.14, 0.78 - d));
  const double gamma = std::exp(std::log(20.0) * u(rng));
  std::ostringstream y;
  y.precision(12);
  y << "robot: {links: [0.46, 0.43, 0.11], vsa: {c0: 0.001, xi: 5.86, compliance_limits: [0.001, 10]}}\n"
    << "task:\n  space: particle_planar\n  motion: {type: circle, center: [" << d * std::cos(a) << ", " << d * std::sin(a)
    << "], radius: " << radius << ", phase: " << a << "}\n"
    << "  compliance: {type: eigen, lambda2: 0.1, aspect_ratio: " << gamma << ", angle: {linear: [" << a + kPi / 2 << ", "
    << a + 5 * kPi / 2 << "]}}\n";
  return io::parse_config(YAML::Load(y.str()), "random crank");
}

}  // namespace bb::testing
