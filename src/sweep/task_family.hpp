#pragma once
// Task families for sweeps: homotopy-rich tasks generated with a fixed seed, each written out as an
// ordinary experiment config (so that any run of a sweep can be rerun alone).
#include <cstdint>
#include <string>
#include <vector>

namespace bb::sweep {

/// `ch3_crossings`: splines of the Ch. 3 arm whose distance from the base crosses the coregular
/// circle d3 = 7/15 K times, radii alternating outside (0.52-0.66) and inside (0.37-0.42) the circle
/// and above d2 = 1/3. Free or fixed ends: K + 1 waypoints at uniform t, angles advancing by 18-32
/// degrees (start and end configurations projected onto the task's end points). Periodic ends (K
/// even): a closed spline (periodic end conditions) once around the base through max(K, 8)
/// waypoints at jittered, evenly spread angles, in K alternating runs outside and inside d3.
/// `dwell` (K >= 4) repeats one outer waypoint (the task nearly stands still there, so a path that must
/// change its elbow pays for it locally). A draw is kept only when the task, as the toolkit reads it,
/// crosses d3 exactly K times, transversally, within (d2, reach) by 0.01 (the spline can overshoot
/// between waypoints).
///
/// `ch4_crank`: crank variants (Sec. 4.6, (4.16)-(4.18)) for the 3R-VSA of experiments/
/// ch4_crank_gamma2.yaml: a circle of radius 0.08-0.25 about a centre at distance 0.3-0.65 from the
/// base in a direction within 45 degrees of the x axis, the whole circle within (0.1, 0.9) of the
/// base; the compliance ellipse's large axis lambda2 = 0.1 radial, the small one lambda2 / gamma
/// tangential, gamma drawn log-uniformly from `aspect_ratio` [lo, hi] (default [2, 10]); periodic ends.
/// The start is projected onto the task from a fixed guess (its q1 turned towards the centre).
struct TaskFamilySpec {
  std::string family = "ch3_crossings";
  std::vector<int> crossings;  ///< K, each in [2, 48] (ch3_crossings only)
  int count = 1;               ///< tasks per K (ch4_crank: tasks)
  std::uint64_t seed = 1;
  std::string ends = "free";   ///< free, fixed or periodic (ch3_crossings only)
  bool dwell = false;
  double aspect_ratio_min = 2.0, aspect_ratio_max = 10.0;  ///< ch4_crank only
};

struct GeneratedTask {
  std::string name;   ///< ch3_crossings_K12_s7_0, ch4_crank_s7_0
  int crossings = -1; ///< K (-1 for a crank)
  int index = 0;      ///< 0 .. count - 1
  std::string yaml;   ///< a complete experiment config
};

/// Throws bb::InvalidInput naming the offending key of `tasks` (prefix "tasks.").
void validate(const TaskFamilySpec& spec);
/// The tasks in order K, then index; the same for the same spec on every machine (the random
/// numbers come from a fixed generator, splitmix64, not from the standard library's distributions).
[[nodiscard]] std::vector<GeneratedTask> generate_tasks(const TaskFamilySpec& spec);

}  // namespace bb::sweep
