#pragma once
// The immutable model of a planar serial chain of n_p >= 2 revolute joints (Sec. 2.2.1, 2.5, 3.7.1):
// link lengths, optional kinematic joint limits, optional VSA at every joint, optional gravity
// (link weights, mass centres mid-link) and optional transmission ratios (W = diag(rho^2), (3.15)).
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "rikc/types.hpp"
#include "rikc/vsa_profile.hpp"

namespace bb::rikc {

struct JointInterval {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
};

class PlanarChain {
 public:
  struct Parameters {
    std::vector<double> link_lengths;                        ///< l_1..l_np, each > 0
    std::vector<std::optional<JointInterval>> joint_limits;  ///< empty, or one (possibly unset) per joint
    std::optional<VsaProfile> vsa;                           ///< the same VSA at every joint, or a rigid arm
    std::vector<double> gravity_weights;                     ///< empty (no gravity) or w_1..w_np, normalised by f_g
    std::vector<double> transmission_ratios;                 ///< empty (all 1) or rho_1..rho_np > 0
  };

  /// Throws bb::InvalidInput naming the offending parameter.
  explicit PlanarChain(Parameters parameters);

  [[nodiscard]] int kinematic_joints() const { return static_cast<int>(params_.link_lengths.size()); }
  [[nodiscard]] bool has_vsa() const { return params_.vsa.has_value(); }
  [[nodiscard]] bool has_gravity() const { return !params_.gravity_weights.empty(); }
  /// n: n_p for a rigid arm, 2 n_p with VSAs (q = [q_p; q_c]).
  [[nodiscard]] int joint_coordinates() const { return has_vsa() ? 2 * kinematic_joints() : kinematic_joints(); }
  [[nodiscard]] double link_length(int i) const { return params_.link_lengths[static_cast<size_t>(i)]; }
  [[nodiscard]] double reach() const;
  [[nodiscard]] const VsaProfile& vsa() const;
  [[nodiscard]] double gravity_weight(int i) const { return params_.gravity_weights[static_cast<size_t>(i)]; }
  [[nodiscard]] double transmission_ratio(int i) const {
    return params_.transmission_ratios.empty() ? 1.0 : params_.transmission_ratios[static_cast<size_t>(i)];
  }
  [[nodiscard]] const Parameters& parameters() const { return params_; }

  /// Limits of joint coordinate i in [0, n): a kinematic joint limit (infinite if none) or the VSA's
  /// compliance limits.
  [[nodiscard]] double lower_limit(int i) const { return lower_[static_cast<size_t>(i)]; }
  [[nodiscard]] double upper_limit(int i) const { return upper_[static_cast<size_t>(i)]; }
  [[nodiscard]] bool has_limits(int i) const;
  /// Throws bb::InvalidInput unless a configuration has joint_coordinates() entries.
  void check_configuration_size(Eigen::Index size) const;
  /// "q1".. for a rigid arm, "qp1".."qc1".. with VSAs.
  [[nodiscard]] std::string coordinate_name(int i) const;

 private:
  Parameters params_;
  std::vector<double> lower_, upper_;
};

}  // namespace bb::rikc
