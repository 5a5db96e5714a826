#pragma once
// All feasible self-motion paths of one task point, found without knowing the arm: random seed
// configurations are projected onto the task point, and each seed that lies on no path found so
// far is traced. Used to count self-motion manifolds (Sec. 3.7.1: 2, 1, 2, 1 in the four W-sheets
// of the Ch. 3 arm) and to sample solution surfaces.
#include <vector>

#include "selfmotion/self_motion_tracer.hpp"

namespace bb::selfmotion {

struct ManifoldSearchOptions {
  int seeds = 64;                     ///< random seed configurations
  unsigned random_seed = 1;           ///< of the generator: runs are repeatable
  double duplicate_tolerance = 1e-5;  ///< a seed this close to a found path lies on it
};

/// Every distinct feasible self-motion path through the projected seeds, in the order found. A seed
/// whose projection fails or that cannot be traced (singular) is skipped; `stop` ends the search
/// early with the paths found so far.
[[nodiscard]] std::vector<SelfMotionPath> find_self_motion_paths(SelfMotionTracer& tracer, const TaskVector& x,
                                                                 const ManifoldSearchOptions& options = {},
                                                                 const TerminationCondition& stop = {});

}  // namespace bb::selfmotion
