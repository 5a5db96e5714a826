#pragma once
// What the bb-roadmap needs to know about one arm (Sec. 3.4.5): the geometric conditions of its
// coregular values, the number of self-motion manifolds of each W-sheet, the singular configuration
// of a coregular self-motion, and the singularity connection paths of a W-sheet together with the
// function whose zero crossings a joint path makes when it crosses one (Sec. 3.4.2). Everything
// else in src/roadmap (sub-task roadmaps, routes, counting, homotopy bookkeeping) is written against
// this interface and does not know which arm it serves.
#include <string>
#include <vector>

#include "rikc/task_manipulation_path.hpp"
#include "rikc/types.hpp"

namespace bb::roadmap {

/// A task instance on a coregular value: the task path crosses the geometric condition `condition`
/// of the arm at time t (t = 0 or 1 when a task end lies on it).
struct CoregularValue {
  double t = 0.0;
  int condition = 0;  ///< which of the arm's conditions (for the planar 3R: 0, 1, 2 for d1, d2, d3)
};

class BifurcationModel {
 public:
  virtual ~BifurcationModel() = default;
  [[nodiscard]] virtual std::string name() const = 0;

  /// The coregular values along the task, increasing in t, by root finding of the geometric
  /// conditions. Throws bb::InvalidInput when the task touches a condition without crossing it (the
  /// roadmap needs transversal crossings).
  [[nodiscard]] virtual std::vector<CoregularValue> coregular_values(const rikc::TaskManipulationPath& task) const = 0;
  /// The W-sheet (an index) containing the regular task point x.
  [[nodiscard]] virtual int sheet(const TaskVector& x) const = 0;
  /// The number of self-motion manifolds of a W-sheet.
  [[nodiscard]] virtual int manifold_count(int sheet) const = 0;
  /// The singular configuration of the coregular self-motion at x, on condition `condition`.
  [[nodiscard]] virtual JointVector singular_configuration(const TaskVector& x, int condition) const = 0;

  /// The number of singularity connection paths of a W-sheet (paths over the solution space joining
  /// the singularities at its coregular values); 0 when the arm has none there.
  [[nodiscard]] virtual int connection_paths(int sheet) const = 0;
  /// The configuration on connection path `path` (0 = A, 1 = B) realising the task point x.
  [[nodiscard]] virtual JointVector connection_configuration(int sheet, int path, const TaskVector& x) const = 0;
  /// The crossing function of the sheet's connection paths: an angle in (-pi, pi] that is zero
  /// exactly on them, with its gradient in q; a joint path crosses a connection path where it
  /// changes sign continuously.
  [[nodiscard]] virtual double connection_function(int sheet, const TaskVector& x, const JointVector& q,
                                                   JointVector* gradient = nullptr) const = 0;
  /// Which connection path (0 or 1) a configuration with connection_function = 0 lies on.
  [[nodiscard]] virtual int connection_path_of(int sheet, const TaskVector& x, const JointVector& q) const = 0;
};

}  // namespace bb::roadmap
