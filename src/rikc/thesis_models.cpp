#include "rikc/thesis_models.hpp"

#include <numbers>

namespace bb::rikc {
namespace {
TwistVector vec(std::initializer_list<double> v) {
  TwistVector out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}
ComplianceMatrix diag(std::initializer_list<double> v) {
  const auto n = static_cast<Eigen::Index>(v.size());
  ComplianceMatrix c = ComplianceMatrix::Zero(n, n);
  Eigen::Index i = 0;
  for (double x : v) c(i, i) = x, ++i;
  return c;
}
}  // namespace

PlanarChain three_r_vsa(bool gravity) {
  PlanarChain::Parameters p;
  p.link_lengths = {0.46, 0.43, 0.11};
  p.vsa = VsaProfile{};
  if (gravity) p.gravity_weights = {0.46, 0.43, 0.11};
  return PlanarChain(std::move(p));
}

PlanarChain five_r_vsa() {
  PlanarChain::Parameters p;
  p.link_lengths = {0.4, 0.3, 0.15, 0.1, 0.05};
  p.vsa = VsaProfile{};
  return PlanarChain(std::move(p));
}

PlanarChain chapter3_arm() {
  PlanarChain::Parameters p;
  p.link_lengths = {0.4, 1.0 / 3.0, 4.0 / 15.0};
  p.transmission_ratios = {1.0, 1.0 / 3.0 + 4.0 / 15.0, 4.0 / 15.0};
  return PlanarChain(std::move(p));
}

TaskManipulationPath block_sliding_task() {
  EigenCompliance::Profiles c;
  c.lambda2 = ScalarProfile::constant(0.1);
  c.aspect_ratio = ScalarProfile::power(11.0, -1.0, 10.0);  // (2.40)
  c.angle = ScalarProfile::constant(0.0);
  return TaskManipulationPath(TaskSpace{TaskKind::kParticlePlanar, true},
                              std::make_shared<LinearMotion>(vec({0.3, 0.15}), vec({0.7, 0.15})),
                              std::make_shared<EigenCompliance>(std::move(c)));
}

TaskManipulationPath crank_task(double gamma) {
  constexpr double kPi = std::numbers::pi;
  EigenCompliance::Profiles c;
  c.lambda2 = ScalarProfile::constant(0.1);
  c.aspect_ratio = ScalarProfile::constant(gamma);
  c.angle = ScalarProfile::linear(kPi / 2.0, kPi / 2.0 + 2.0 * kPi);  // u1 = (-sin 2 pi t, cos 2 pi t)
  return TaskManipulationPath(TaskSpace{TaskKind::kParticlePlanar, true},
                              std::make_shared<CircleMotion>(Vector2(0.5, 0.0), 0.2, 0.0, 1.0),
                              std::make_shared<EigenCompliance>(std::move(c)));
}

TaskManipulationPath five_r_task(TaskKind kind) {
  constexpr double kPi = std::numbers::pi;
  if (kind == TaskKind::kParticlePlanar)
    return TaskManipulationPath(TaskSpace{kind, true}, std::make_shared<LinearMotion>(vec({0.1, 0.0}), vec({0.5, 0.0})),
                                std::make_shared<LinearCompliance>(diag({0.1, 0.1}), diag({0.05, 0.05})));
  return TaskManipulationPath(TaskSpace{kind, true},
                              std::make_shared<LinearMotion>(vec({0.1, 0.0, kPi / 2}), vec({0.5, 0.0, kPi / 2})),
                              std::make_shared<LinearCompliance>(diag({0.1, 0.1, 10.0}), diag({0.05, 0.05, 10.0})));
}

}  // namespace bb::rikc
