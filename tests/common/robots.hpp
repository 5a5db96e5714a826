#pragma once
// Robots, tasks and oracles shared by the tests and the benchmarks, built in code.
#include <Eigen/Core>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "rikc/planar_chain.hpp"
#include "rikc/task_space.hpp"
#include "rikc/thesis_models.hpp"

namespace bb::testing {

struct RobotCase {
  std::string name;
  rikc::PlanarChain chain;
  rikc::TaskSpace space;
};

/// 3R, 5R and 7R planar chains: rigid (kinematic tasks), with VSAs, and with VSAs and gravity,
/// each for the particle and the general planar task space.
inline std::vector<RobotCase> robot_cases() {
  std::vector<RobotCase> out;
  const std::vector<std::vector<double>> links = {{0.46, 0.43, 0.11}, {0.4, 0.3, 0.15, 0.1, 0.05},
                                                  {0.25, 0.2, 0.15, 0.15, 0.1, 0.1, 0.05}};
  for (const auto& l : links) {
    const std::string n = std::to_string(l.size()) + "R";
    for (int variant = 0; variant < 3; ++variant) {
      rikc::PlanarChain::Parameters p;
      p.link_lengths = l;
      std::string name = n;
      if (variant >= 1) p.vsa = rikc::VsaProfile{}, name += "_vsa";
      if (variant == 2) {
        for (double li : l) p.gravity_weights.push_back(li);
        name += "_gravity";
      }
      if (variant == 0) {
        for (size_t i = 0; i < l.size(); ++i) p.transmission_ratios.push_back(1.0 + 0.3 * static_cast<double>(i));
        name += "_rigid";
      }
      for (auto kind : {rikc::TaskKind::kParticlePlanar, rikc::TaskKind::kGeneralPlanar}) {
        rikc::TaskSpace space{kind, variant >= 1};
        rikc::PlanarChain chain(p);
        if (chain.joint_coordinates() <= space.dim()) continue;  // not redundant (e.g. 3R general VSA)
        out.push_back({name + (kind == rikc::TaskKind::kParticlePlanar ? "_particle" : "_general"), chain, space});
      }
    }
  }
  return out;
}

/// Indices into robot_cases() of the cases that satisfy a predicate.
template <typename Predicate>
std::vector<int> robot_case_indices(Predicate keep) {
  std::vector<int> out;
  const auto cases = robot_cases();
  for (size_t i = 0; i < cases.size(); ++i)
    if (keep(cases[i])) out.push_back(static_cast<int>(i));
  return out;
}

inline std::string robot_case_name(int index) { return robot_cases()[static_cast<size_t>(index)].name; }

/// A random configuration: angles uniform in [-pi, pi], compliances log-uniform in [0.01, 5].
inline JointVector random_configuration(const rikc::PlanarChain& chain, std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-3.14159, 3.14159), logc(std::log(0.01), std::log(5.0));
  JointVector q(chain.joint_coordinates());
  const int np = chain.kinematic_joints();
  for (int i = 0; i < np; ++i) q[i] = angle(rng);
  for (int i = np; i < q.size(); ++i) q[i] = std::exp(logc(rng));
  return q;
}

/// Central finite-difference Jacobian of f: R^n -> R^m at q with step h (error O(h^2)).
inline Eigen::MatrixXd finite_difference(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                         const Eigen::VectorXd& q, double h) {
  const Eigen::VectorXd f0 = f(q);
  Eigen::MatrixXd J(f0.size(), q.size());
  for (Eigen::Index k = 0; k < q.size(); ++k) {
    Eigen::VectorXd qp = q, qm = q;
    const double hk = h * std::max(1.0, std::abs(q[k]));
    qp[k] += hk;
    qm[k] -= hk;
    J.col(k) = (f(qp) - f(qm)) / (2.0 * hk);
  }
  return J;
}

}  // namespace bb::testing
