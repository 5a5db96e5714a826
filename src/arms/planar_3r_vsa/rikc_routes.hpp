#pragma once
// The routes of the 3R-VSA's bb-roadmap (Sec. 4.5): the directed paths of its DAG from a start
// node to a terminal node, each a homotopy class of joint paths realising the task (Step 2 of the
// bb-algorithm, Sec. 3.3, on the roadmap of Ch. 4), and a joint path in each class (its seed for
// the deformation of Sec. 3.6): the followed self-motion paths' midlines, edge after edge, in
// closed form.
#include <cstddef>
#include <string>
#include <vector>

#include "arms/planar_3r_vsa/rikc_roadmap.hpp"
#include "instant/instantaneous_planner.hpp"

namespace bb::arms {

struct RikcRoute {
  std::vector<int> edges;    ///< roadmap edges, from the start to the terminal
  int start = 0, terminal = 0;  ///< nodes
  Elbow elbow = Elbow::kUp;
  bool cyclic = false;       ///< the terminal lies on the start's own feasible path (t = 1 is t = 0)
  std::string text;          ///< the nodes' labels and the C_f crossings passed: "S1 C2 B3 T1"
};

struct RikcRoutes {
  std::vector<RikcRoute> routes;  ///< by start, then depth first in edge order
  bool complete = true;           ///< false: more than max_routes, the first max_routes listed
};

/// Every route of the roadmap (only the cyclic ones when `cyclic_only`), at most max_routes.
[[nodiscard]] RikcRoutes rikc_routes(const RikcRoadmap& roadmap, bool cyclic_only, std::size_t max_routes);

/// A joint path in the route's class: the followed midlines of its edges, each point's
/// configuration in closed form, and a configuration at each of `at_times` (the middle of the
/// route's feasible path there, rikc_route_configuration), the kinematic angles continued (no
/// jumps of 2 pi), from t = 0 to t = 1. With `close` (a cyclic route) the last configuration is set
/// to the first plus the whole turns its kinematic angles made (periodic ends, (3.3)). Throws
/// bb::InvalidInput when a followed point is not a configuration (on an alignment), naming its time.
[[nodiscard]] std::vector<instant::PathSample> rikc_route_seed(const RikcSelfMotionManifolds& manifolds,
                                                               const rikc::TaskManipulationPath& task,
                                                               const RikcRoadmap& roadmap, const RikcRoute& route,
                                                               bool close, const std::vector<double>& at_times = {});

/// The route's feasible self-motion path at one time: psi in [psi_lower, psi_upper] on a manifold.
struct RikcFeasibleInterval {
  int manifold = 0;
  Elbow elbow = Elbow::kUp;
  double psi_lower = 0.0, psi_upper = 0.0;  ///< feasible bounds (every psi strictly between is feasible)
};

/// The route's feasible self-motion path at time t: the one that holds its followed point at t
/// (rikc_route_point) or, where that point is not feasible, the nearest feasible psi of its
/// manifold within 0.5 rad; both bounds bisected to 1e-12 rad. False where no feasible psi is that near.
bool rikc_route_feasible_interval(const RikcSelfMotionManifolds& manifolds, const rikc::TaskManipulationPath& task,
                                  const RikcRoadmap& roadmap, const RikcRoute& route, double t,
                                  RikcFeasibleInterval& interval);

/// The middle of the route's feasible self-motion path at time t, in closed form: from the followed
/// point at t (rikc_route_point), or the nearest feasible psi of its manifold within 0.5 rad where
/// that point is not feasible, both bounds of its feasible path bisected (to 1e-12 rad). False
/// (q unset) where no feasible psi is that near.
bool rikc_route_configuration(const RikcSelfMotionManifolds& manifolds, const rikc::TaskManipulationPath& task,
                              const RikcRoadmap& roadmap, const RikcRoute& route, double t, JointVector& q);

/// The route's followed point at time t (its manifold and psi there): psi linear in t between the
/// followed points around t on one manifold, else the followed point nearest to t.
[[nodiscard]] RikcNodeSide rikc_route_point(const RikcRoadmap& roadmap, const RikcRoute& route, double t);

/// The times of the roadmap's nodes and C_f crossings, increasing, distinct (within 1e-9): between
/// two consecutive ones the feasible self-motion paths do not change, so one deformation node
/// between each pair pins a joint path to its route.
[[nodiscard]] std::vector<double> rikc_event_times(const RikcRoadmap& roadmap);

}  // namespace bb::arms
