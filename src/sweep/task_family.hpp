#pragma once
// Task families for sweeps: homotopy-rich tasks generated with a fixed seed, each written out as an
// ordinary experiment config (so that any run of a sweep can be rerun alone).
#include <cstdint>
#include <string>
#include <vector>

namespace bb::sweep {

/// `ch3_crossings`: splines of the Ch. 3 arm whose distance from the base crosses the coregular
/// circle d3 = 7/15 K times: K + 1 waypoints at uniform t, angles advancing by 18-32 degrees, radii
/// alternating outside (0.52-0.66) and inside (0.37-0.42) the circle and above d2 = 1/3. `dwell`
/// repeats one outer waypoint (the task nearly stands still there, so a path that must change its
/// elbow pays for it locally). Ends free or fixed (start and end configurations projected onto the
/// task's end points). A draw is kept only when the task, as the toolkit reads it, crosses d3 exactly
/// K times, transversally, within (d2, reach) by 0.01 (the spline can overshoot between waypoints).
struct TaskFamilySpec {
  std::string family = "ch3_crossings";
  std::vector<int> crossings;  ///< K, each in [2, 48]
  int count = 1;               ///< tasks per K
  std::uint64_t seed = 1;
  std::string ends = "free";   ///< free or fixed
  bool dwell = false;
};

struct GeneratedTask {
  std::string name;   ///< ch3_crossings_K12_s7_0
  int crossings = 0;
  int index = 0;      ///< 0 .. count - 1
  std::string yaml;   ///< a complete experiment config
};

/// Throws bb::InvalidInput naming the offending key of `tasks` (prefix "tasks.").
void validate(const TaskFamilySpec& spec);
/// The tasks in order K, then index; the same for the same spec on every machine (the random
/// numbers come from a fixed generator, splitmix64, not from the standard library's distributions).
[[nodiscard]] std::vector<GeneratedTask> generate_tasks(const TaskFamilySpec& spec);

}  // namespace bb::sweep
