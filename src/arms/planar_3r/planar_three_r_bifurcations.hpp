#pragma once
// The bifurcation model of a planar 3R chain on particle tasks, any link lengths (Sec. 3.7.1): the
// three aligned configurations [q1, pi, 0], [q1, pi, pi], [q1, 0, pi] put the tip at the distances
// d1 = |l1 - l2 - l3|, d2 = |l1 - l2 + l3|, d3 = |l1 + l2 - l3| from the base; those that are not a
// workspace boundary are coregular values and divide the workspace into W-sheets (rings). The
// singularity connection paths of a W-sheet are the inverse kinematics of an equivalent
// non-redundant mechanism with two twists dependent (Sec. 3.4.2): twists 1 and 2 (link 1 along
// +-p), 2 and 3 (q3 = 0 or pi) or 1 and 3 (link 3 along +-p); each such family exists on a range of
// |p| bounded where its two-link sub-chain stretches or folds, i.e. where it meets an aligned
// configuration. The family whose range is exactly the W-sheet joins the singularities at both of
// the sheet's coregular values; its two elbow solutions are the connection paths A and B.
// (For the Ch. 3 arm: q3 = pi in W-sheet 3, link 1 along +p in W-sheet 4, none in W-sheet 2.)
#include <array>
#include <memory>
#include <optional>

#include "rikc/planar_chain.hpp"
#include "roadmap/bifurcation_model.hpp"

namespace bb::arms {

class PlanarThreeRBifurcations final : public roadmap::BifurcationModel {
 public:
  /// Throws bb::InvalidInput unless the chain is a rigid planar 3R and the task space a particle
  /// task without compliance, or when two coregular radii coincide (degenerate link lengths).
  PlanarThreeRBifurcations(const rikc::PlanarChain& chain, const rikc::TaskSpace& space);

  [[nodiscard]] std::string name() const override { return "planar 3R"; }
  [[nodiscard]] std::vector<roadmap::CoregularValue> coregular_values(const rikc::TaskManipulationPath& task) const override;
  [[nodiscard]] int sheet(const TaskVector& x) const override;
  [[nodiscard]] int manifold_count(int sheet) const override;
  [[nodiscard]] JointVector singular_configuration(const TaskVector& x, int condition) const override;
  [[nodiscard]] int connection_paths(int sheet) const override;
  [[nodiscard]] JointVector connection_configuration(int sheet, int path, const TaskVector& x) const override;
  [[nodiscard]] double connection_function(int sheet, const TaskVector& x, const JointVector& q,
                                           JointVector* gradient = nullptr) const override;
  [[nodiscard]] int connection_path_of(int sheet, const TaskVector& x, const JointVector& q) const override;

  /// The distance of condition c (0, 1, 2 for d1, d2, d3) and whether it is a coregular value.
  [[nodiscard]] double condition_radius(int c) const { return radius_[static_cast<size_t>(c)]; }
  [[nodiscard]] bool is_coregular(int c) const { return coregular_[static_cast<size_t>(c)]; }
  /// The W-sheets as radius intervals, from the inner workspace boundary to the reach.
  [[nodiscard]] const std::vector<std::array<double, 2>>& sheets() const { return sheets_; }

  /// A connection family: twists `pair` (12, 23 or 13) dependent, with sign sigma (+1, -1).
  struct Family {
    int pair = 0;
    int sigma = 1;
  };
  [[nodiscard]] std::optional<Family> family(int sheet) const;

 private:
  void check_sheet(int sheet) const;
  double l1_, l2_, l3_;
  std::array<double, 3> radius_{};
  std::array<bool, 3> coregular_{};
  std::vector<std::array<double, 2>> sheets_;
  std::vector<int> manifolds_;
  std::vector<std::optional<Family>> families_;
};

}  // namespace bb::arms
