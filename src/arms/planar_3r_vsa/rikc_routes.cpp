#include "arms/planar_3r_vsa/rikc_routes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/angles.hpp"
#include "core/error.hpp"
#include "rikc/actuator_map.hpp"

namespace bb::arms {

RikcRoutes rikc_routes(const RikcRoadmap& roadmap, bool cyclic_only, std::size_t max_routes) {
  RikcRoutes out;
  const size_t n = roadmap.nodes.size();
  std::vector<std::vector<int>> leaving(n);
  for (size_t e = 0; e < roadmap.edges.size(); ++e) leaving[static_cast<size_t>(roadmap.edges[e].from)].push_back(static_cast<int>(e));
  const auto text = [&](const std::vector<int>& edges) {
    std::string s = roadmap.nodes[static_cast<size_t>(roadmap.edges[static_cast<size_t>(edges.front())].from)].label;
    for (const int e : edges) {
      const auto& edge = roadmap.edges[static_cast<size_t>(e)];
      for (const int c : edge.via) s += " C" + std::to_string(c + 1);
      s += " " + roadmap.nodes[static_cast<size_t>(edge.to)].label;
    }
    return s;
  };
  for (size_t k = 0; k < roadmap.starts.size() && out.complete; ++k) {
    const int s = roadmap.starts[k];
    const auto& closing = k < roadmap.closing_terminals.size() ? roadmap.closing_terminals[k] : std::vector<int>{};
    // depth first, iteratively: the stack holds the next leaving edge to try at each depth
    std::vector<int> edges;
    std::vector<size_t> next{0};
    std::vector<int> at{s};
    while (!next.empty() && out.complete) {
      const int node = at.back();
      const auto& options = leaving[static_cast<size_t>(node)];
      if (next.back() >= options.size()) {
        next.pop_back();
        at.pop_back();
        if (!edges.empty()) edges.pop_back();
        continue;
      }
      const int e = options[next.back()++];
      const int to = roadmap.edges[static_cast<size_t>(e)].to;
      edges.push_back(e);
      if (roadmap.nodes[static_cast<size_t>(to)].kind == RikcNodeKind::kTerminal) {
        const bool cyclic = std::find(closing.begin(), closing.end(), to) != closing.end();
        if (cyclic || !cyclic_only) {
          if (out.routes.size() >= max_routes) {
            out.complete = false;
            break;
          }
          out.routes.push_back({edges, s, to, roadmap.nodes[static_cast<size_t>(s)].elbow, cyclic, text(edges)});
        }
        edges.pop_back();
        continue;
      }
      next.push_back(0);
      at.push_back(to);
    }
  }
  return out;
}

std::vector<instant::PathSample> rikc_route_seed(const RikcSelfMotionManifolds& manifolds, const rikc::TaskManipulationPath& task,
                                                 const RikcRoadmap& roadmap, const RikcRoute& route, bool close,
                                                 const std::vector<double>& at_times) {
  std::vector<instant::PathSample> out;
  const auto& chain = manifolds.chain();
  const int np = chain.kinematic_joints();
  for (const int e : route.edges) {
    for (const auto& side : roadmap.edges[static_cast<size_t>(e)].path) {
      if (!out.empty() && side.t <= out.back().t) continue;
      TaskVector x;
      task.evaluate(side.t, x);
      const Vector2 p(x[0], x[1]);
      instant::PathSample s;
      s.t = side.t;
      if (!manifolds.configuration(x, manifolds.manifold(p, side.manifold).elbow, side.psi, s.q))
        throw InvalidInput("route " + route.text + ": no configuration at t = " + std::to_string(side.t) + " (on a twist alignment)");
      out.push_back(std::move(s));
    }
  }
  if (out.size() < 2 || std::abs(out.front().t) > 1e-12 || std::abs(out.back().t - 1.0) > 1e-12)
    throw InvalidInput("route " + route.text + ": its followed paths do not span t = 0 to 1");
  out.front().t = 0.0;
  out.back().t = 1.0;
  for (const double t : at_times) {  // exact configurations at the requested times
    instant::PathSample s;
    s.t = std::clamp(t, 0.0, 1.0);
    if (!rikc_route_configuration(manifolds, task, roadmap, route, s.t, s.q)) continue;
    auto it = std::lower_bound(out.begin(), out.end(), s.t, [](const auto& a, double v) { return a.t < v; });
    if (it != out.end() && std::abs(it->t - s.t) < 1e-12)
      it->q = s.q;
    else
      out.insert(it, std::move(s));
  }
  for (size_t k = 1; k < out.size(); ++k)  // the kinematic angles continued from the point before
    for (int i = 0; i < np; ++i) {
      const double prev = out[k - 1].q[i];
      out[k].q[i] = prev + std::remainder(out[k].q[i] - prev, 2.0 * std::numbers::pi);
    }
  if (close) {
    JointVector q = out.front().q;
    for (int i = 0; i < np; ++i) {
      const double turns = std::round((out.back().q[i] - q[i]) / (2.0 * std::numbers::pi));
      q[i] += 2.0 * std::numbers::pi * turns;
    }
    out.back().q = q;
  }
  for (auto& s : out) rikc::actuator_map(chain, s.q, s.phi);
  return out;
}

bool rikc_route_feasible_interval(const RikcSelfMotionManifolds& manifolds, const rikc::TaskManipulationPath& task,
                                  const RikcRoadmap& roadmap, const RikcRoute& route, double t,
                                  RikcFeasibleInterval& interval) {
  const RikcNodeSide side = rikc_route_point(roadmap, route, t);
  TaskVector x;
  task.evaluate(t, x);
  const RikcManifold m = manifolds.manifold(Vector2(x[0], x[1]), side.manifold);
  const double width = m.psi_upper - m.psi_lower;
  JointVector trial;
  const auto feasible = [&](double o) {
    return o > 0.0 && o < width && manifolds.configuration(x, m.elbow, m.psi_lower + o, trial) && manifolds.within_limits(trial);
  };
  double o = wrap_to_period(side.psi - m.psi_lower, kTwoPi);
  if (!feasible(o)) {
    double found = std::numeric_limits<double>::quiet_NaN();
    for (double d = 1e-10; d < 0.5 && std::isnan(found); d *= 1.3) {
      if (feasible(o - d))
        found = o - d;
      else if (feasible(o + d))
        found = o + d;
    }
    if (std::isnan(found)) return false;
    o = found;
  }
  const auto bound = [&](int dir) {  // steps growing from 1e-10 to the first infeasible one, then bisection
    double a = o, b = std::numeric_limits<double>::quiet_NaN();
    for (double step = 1e-10; std::isnan(b); step = std::min(1.5 * step, 1e-2)) {
      const double next = a + dir * step;
      if (next <= 0.0 || next >= width || !feasible(next))
        b = std::clamp(next, 0.0, width);
      else
        a = next;
    }
    while (std::abs(b - a) > 1e-12) {
      const double mid = 0.5 * (a + b);
      (feasible(mid) ? a : b) = mid;
    }
    return a;
  };
  interval.manifold = side.manifold;
  interval.elbow = m.elbow;
  interval.psi_lower = m.psi_lower + bound(-1);
  interval.psi_upper = m.psi_lower + bound(1);
  return true;
}

bool rikc_route_configuration(const RikcSelfMotionManifolds& manifolds, const rikc::TaskManipulationPath& task,
                              const RikcRoadmap& roadmap, const RikcRoute& route, double t, JointVector& q) {
  RikcFeasibleInterval interval;
  if (!rikc_route_feasible_interval(manifolds, task, roadmap, route, t, interval)) return false;
  TaskVector x;
  task.evaluate(t, x);
  JointVector trial;
  const double mid = 0.5 * (interval.psi_lower + interval.psi_upper);
  // (a band that is not convex in psi cannot be: its bounds are its ends)
  if (!(manifolds.configuration(x, interval.elbow, mid, trial) && manifolds.within_limits(trial))) return false;
  q = trial;
  return true;
}

RikcNodeSide rikc_route_point(const RikcRoadmap& roadmap, const RikcRoute& route, double t) {
  RikcNodeSide best, before;
  bool have_before = false;
  double distance = std::numeric_limits<double>::infinity();
  for (const int e : route.edges)
    for (const auto& side : roadmap.edges[static_cast<size_t>(e)].path) {
      if (have_before && before.t <= t && side.t >= t && side.manifold == before.manifold && side.t > before.t) {
        // between two followed points of one manifold: psi linear in t between them
        const double w = (t - before.t) / (side.t - before.t);
        return {side.manifold, t, before.psi + w * (side.psi - before.psi)};
      }
      if (std::abs(side.t - t) < distance) {
        distance = std::abs(side.t - t);
        best = side;
      }
      before = side;
      have_before = true;
    }
  return best;
}

std::vector<double> rikc_event_times(const RikcRoadmap& roadmap) {
  std::vector<double> t;
  for (const auto& n : roadmap.nodes) t.push_back(n.t);
  for (const auto& c : roadmap.crossings) t.push_back(c.t);
  std::sort(t.begin(), t.end());
  std::vector<double> out;
  for (const double v : t)
    if (out.empty() || v - out.back() > 1e-9) out.push_back(v);
  return out;
}

}  // namespace bb::arms
