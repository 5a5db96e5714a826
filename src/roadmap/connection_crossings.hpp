#pragma once
// The signed crossings of a joint path with the singularity connection paths of a W-sheet
// (Sec. 3.4.2, steps 1-4): where the model's crossing function g(x(t), q(t)) changes sign
// continuously, the path crosses connection path A or B; the crossing counts +1 when it moves in
// the positive orientation of the self-motion there (sign(dg) * sign(grad g . n), n the self-motion
// tangent with det[J W^-1/2; n^T] > 0; the orientation is continuous over the regular solution
// surface, so the sign is the same for both connection paths of one surface). The net counts
// (h_A, h_B) together with the end branches identify the sub-task homotopy class.
#include <array>
#include <vector>

#include "instant/instantaneous_planner.hpp"
#include "roadmap/bifurcation_model.hpp"
#include "selfmotion/self_motion_tracer.hpp"

namespace bb::roadmap {

struct ConnectionCrossing {
  double t = 0.0;
  int path = 0;  ///< 0 = A, 1 = B
  int sign = 0;  ///< +1 or -1
};

/// The crossings of the samples with t in [t0, t1] (a sub-task in W-sheet `sheet`), in time order.
/// The samples must be dense enough that g changes by less than pi / 2 between two of them.
[[nodiscard]] std::vector<ConnectionCrossing> connection_crossings(const BifurcationModel& model, int sheet,
                                                                   const rikc::TaskManipulationPath& task,
                                                                   selfmotion::SelfMotionTracer& tracer,
                                                                   const std::vector<instant::PathSample>& samples,
                                                                   double t0, double t1);

/// The net signed crossings (h_A, h_B).
[[nodiscard]] std::array<int, 2> net_crossings(const std::vector<ConnectionCrossing>& crossings);

}  // namespace bb::roadmap
