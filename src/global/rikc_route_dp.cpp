#include "global/rikc_route_dp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.hpp"
#include "global/rikc_step_cost.hpp"

namespace bb::global {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

void RikcRouteDpOptions::validate() const {
  if (slices < 2) throw InvalidInput("dp_seed.slices: expected at least 2, got " + std::to_string(slices));
  if (!(psi_step > 0.0 && psi_step <= 0.5)) throw InvalidInput("dp_seed.psi_step: expected a step in (0, 0.5] rad, got " + std::to_string(psi_step));
  if (!(max_psi_step >= psi_step && max_psi_step <= 2.0 * std::numbers::pi))
    throw InvalidInput("dp_seed.max_psi_step: expected a step in [psi_step, 2 pi] rad, got " + std::to_string(max_psi_step));
  for (const double o : event_offsets)
    if (!(o > 0.0 && o < 0.1)) throw InvalidInput("dp_seed.event_offsets: expected times in (0, 0.1), got " + std::to_string(o));
}

namespace {

// the DP on [from, to] (`uniform` slices, and beside the events); close: equal ends of a cyclic
// route. slice_at_times: at_times are slices too; else the path is interpolated at them (psi
// linear between its slices: the slices keep the spacing that lets the grid's velocities, multiples
// of psi_step / dt, approach a path that tracks the task: slices crowded around node times give a
// staircase whose cheapest grid path can lie in another basin of the class than the minimum)
RikcRouteDpSeed route_dp(const arms::RikcSelfMotionManifolds& manifolds, const rikc::TaskManipulationPath& task,
                         const arms::RikcRoadmap& roadmap, const arms::RikcRoute& route, rikc::Criterion criterion, bool close,
                         double from, double to, int uniform, const std::vector<double>& events, const std::vector<double>& at_times,
                         bool slice_at_times, const RikcRouteDpOptions& options) {
  const auto& chain = manifolds.chain();
  const int np = chain.kinematic_joints(), n = chain.joint_coordinates();
  // the slice times: uniform, requested, beside every event; none within 1e-7 of an event inside
  // (from, to), where a feasible path may pinch to a point or the route change manifolds
  std::vector<double> t;
  for (int j = 0; j < uniform; ++j) t.push_back(from + (to - from) * j / uniform);
  t.push_back(to);
  if (slice_at_times)
    for (const double a : at_times) t.push_back(a);
  for (const double e : events)
    for (const double o : options.event_offsets) t.push_back(e - o), t.push_back(e + o);
  std::sort(t.begin(), t.end());
  std::vector<double> times;
  for (const double v : t) {
    if (v < from || v > to || (!times.empty() && v - times.back() < 1e-9)) continue;
    const bool at_event = v > from && v < to &&
                          std::any_of(events.begin(), events.end(), [&](double e) { return std::abs(v - e) < 1e-7; });
    if (!at_event) times.push_back(v);
  }
  // each slice's samples: the grid points k psi_step inside its feasible path (its middle when
  // none is); a slice whose feasible path is not found is dropped
  struct Slice {
    double t = 0.0;
    std::vector<double> psi;
    std::vector<JointVector> q;
  };
  std::vector<Slice> slices;
  const double h = options.psi_step;
  for (const double ti : times) {
    arms::RikcFeasibleInterval iv;
    if (!arms::rikc_route_feasible_interval(manifolds, task, roadmap, route, ti, iv)) {
      if (slice_at_times && (ti == from || ti == to))
        throw InvalidInput("route " + route.text + ": no feasible self-motion path at t = " + std::to_string(ti));
      continue;
    }
    TaskVector x;
    task.evaluate(ti, x);
    Slice s;
    s.t = ti;
    // (the grid of psi modulo 2 pi: the same orientation gets the same point on every slice)
    const double turn = 2.0 * std::numbers::pi * std::floor((iv.psi_lower + std::numbers::pi) / (2.0 * std::numbers::pi));
    for (double k = std::floor((iv.psi_lower - turn) / h) + 1.0; turn + k * h < iv.psi_upper; k += 1.0)
      s.psi.push_back(turn + k * h);
    if (s.psi.empty()) s.psi.push_back(0.5 * (iv.psi_lower + iv.psi_upper));
    if (!slice_at_times)
      // a piece's DP: also points at fixed fractions of the feasible path near both bounds, where a
      // cheap path can run in a valley along the bound narrower than the grid (near a twist
      // alignment q_c is steep in psi: gamma = 8, [0.675, 0.696], a class's path pays 0.80 there at
      // 0.97-0.9996 of its feasible path, the grid's cheapest 4.5)
      for (const double f : {1e-3, 3e-3, 1e-2, 3e-2, 1e-1})
        for (const double g : {f, 1.0 - f}) s.psi.push_back(iv.psi_lower + g * (iv.psi_upper - iv.psi_lower));
    for (const double psi : s.psi) {
      JointVector q(n);
      if (!manifolds.configuration(x, iv.elbow, psi, q)) q.setConstant(std::numeric_limits<double>::quiet_NaN());
      s.q.push_back(q);
    }
    slices.push_back(std::move(s));
  }
  const int S = static_cast<int>(slices.size());
  if (S < 2) return {};  // (a piece with fewer than two slices on its feasible path: none)
  const auto size_of = [&](int j) { return static_cast<int>(slices[static_cast<size_t>(j)].q.size()); };
  // the steps' costs (3.2): positions linear in t, compliances log-linear, W at the middle;
  // infinite beyond max_psi_step
  std::vector<std::vector<double>> step(static_cast<size_t>(std::max(S - 1, 0)));
  std::vector<bool> windowed(static_cast<size_t>(std::max(S - 1, 0)), true);
  RikcStepScratch scratch;
  // the costs of slice j to j + 1; within max_psi_step only unless `all`
  const auto fill = [&](int j, bool all) {
    const Slice& A = slices[static_cast<size_t>(j)];
    const Slice& B = slices[static_cast<size_t>(j + 1)];
    const int na = size_of(j), nb = size_of(j + 1);
    auto& c = step[static_cast<size_t>(j)];
    c.assign(static_cast<size_t>(na * nb), kInf);
    windowed[static_cast<size_t>(j)] = !all;
    const double dt = B.t - A.t;
    for (int a = 0; a < na; ++a)
      for (int b = 0; b < nb; ++b) {
        if (!all && std::abs(std::remainder(B.psi[static_cast<size_t>(b)] - A.psi[static_cast<size_t>(a)], 2.0 * std::numbers::pi)) >
                        options.max_psi_step)
          continue;
        const JointVector& qa = A.q[static_cast<size_t>(a)];
        const JointVector& qb = B.q[static_cast<size_t>(b)];
        if (!qa.allFinite() || !qb.allFinite()) continue;
        c[static_cast<size_t>(a * nb + b)] = rikc_step_cost(chain, criterion, qa, qb, dt, scratch);
      }
  };
  for (int j = 0; j + 1 < S; ++j) fill(j, false);
  // forward passes: from every start sample when the ends must agree (a cyclic route: t = 0 and
  // t = 1 are one task point and the same feasible path, so the same samples), else from all
  const bool equal_ends = close && S > 1 && size_of(0) == size_of(S - 1);
  std::vector<double> V, next;
  std::vector<std::vector<int>> pred(static_cast<size_t>(S));
  for (int j = 0; j < S; ++j) pred[static_cast<size_t>(j)].assign(static_cast<size_t>(size_of(j)), -1);
  const auto run = [&](int start, bool keep) {
    V.assign(static_cast<size_t>(size_of(0)), kInf);
    for (int a = 0; a < size_of(0); ++a)
      if (start < 0 || a == start) V[static_cast<size_t>(a)] = 0.0;
    for (int j = 0; j + 1 < S; ++j) {
      const int na = size_of(j), nb = size_of(j + 1);
      for (bool again = true; again;) {
        again = false;
        next.assign(static_cast<size_t>(nb), kInf);
        const auto& c = step[static_cast<size_t>(j)];
        for (int a = 0; a < na; ++a) {
          const double va = V[static_cast<size_t>(a)];
          if (!(va < kInf)) continue;
          for (int b = 0; b < nb; ++b) {
            const double v = va + c[static_cast<size_t>(a * nb + b)];
            if (v < next[static_cast<size_t>(b)]) {
              next[static_cast<size_t>(b)] = v;
              if (keep) pred[static_cast<size_t>(j + 1)][static_cast<size_t>(b)] = a;
            }
          }
        }
        // where the route's feasible path moves farther than max_psi_step between two slices (across
        // an event), every step between them is allowed
        if (windowed[static_cast<size_t>(j)] && std::none_of(next.begin(), next.end(), [](double v) { return v < kInf; })) {
          fill(j, true);
          again = true;
        }
      }
      V.swap(next);
    }
  };
  int best_start = -1, best_end = -1;
  double best = kInf;
  if (equal_ends) {
    for (int a = 0; a < size_of(0); ++a) {
      run(a, false);
      if (V[static_cast<size_t>(a)] < best) best = V[static_cast<size_t>(a)], best_start = a, best_end = a;
    }
    if (best_start >= 0) run(best_start, true);
  } else {
    run(-1, true);
    for (int b = 0; b < size_of(S - 1); ++b)
      if (V[static_cast<size_t>(b)] < best) best = V[static_cast<size_t>(b)], best_end = b;
  }
  RikcRouteDpSeed out;
  if (best_end < 0) return out;  // no finite-cost path on the grid
  out.found = true;
  out.cost = best;
  out.path.resize(static_cast<size_t>(S));
  for (int j = S - 1, b = best_end; j >= 0; --j) {
    instant::PathSample& s = out.path[static_cast<size_t>(j)];
    s.t = slices[static_cast<size_t>(j)].t;
    s.q = slices[static_cast<size_t>(j)].q[static_cast<size_t>(b)];
    if (j > 0) b = pred[static_cast<size_t>(j)][static_cast<size_t>(b)];
  }
  for (size_t k = 1; k < out.path.size(); ++k)  // the kinematic angles continued from the sample before
    for (int i = 0; i < np; ++i) {
      const double prev = out.path[k - 1].q[i];
      out.path[k].q[i] = prev + std::remainder(out.path[k].q[i] - prev, 2.0 * std::numbers::pi);
    }
  if (close) {
    JointVector q = out.path.front().q;
    for (int i = 0; i < np; ++i)
      q[i] += 2.0 * std::numbers::pi * std::round((out.path.back().q[i] - q[i]) / (2.0 * std::numbers::pi));
    out.path.back().q = q;
  }
  if (!slice_at_times) {
    // the requested times between the slices: psi linear between the two around it (the continued
    // angles' sum), clamped into the route's feasible path there
    std::vector<instant::PathSample> dense;
    size_t j = 0;  // the next slice to copy
    std::vector<double> wanted;
    for (const double a : at_times)
      if (a > from && a < to) wanted.push_back(a);
    std::sort(wanted.begin(), wanted.end());
    for (const double a : wanted) {
      while (j < out.path.size() && out.path[j].t <= a) dense.push_back(out.path[j++]);
      // (a time within 1e-9 of a slice is that slice: the tolerance the slices were merged with)
      if (j == 0 || j >= out.path.size() || a - dense.back().t < 1e-9 || out.path[j].t - a < 1e-9) continue;
      const auto& A = out.path[j - 1];
      const auto& B = out.path[j];
      const double psi_a = A.q.head(np).sum(), psi_b = B.q.head(np).sum();
      double psi = psi_a + (psi_b - psi_a) * (a - A.t) / (B.t - A.t);
      arms::RikcFeasibleInterval iv;
      if (!arms::rikc_route_feasible_interval(manifolds, task, roadmap, route, a, iv)) continue;
      psi += 2.0 * std::numbers::pi * std::round((0.5 * (iv.psi_lower + iv.psi_upper) - psi) / (2.0 * std::numbers::pi));
      const double inset = std::min(1e-6, 0.25 * (iv.psi_upper - iv.psi_lower));
      psi = std::clamp(psi, iv.psi_lower + inset, iv.psi_upper - inset);
      TaskVector x;
      task.evaluate(a, x);
      instant::PathSample sample;
      sample.t = a;
      sample.q.resize(n);
      if (!manifolds.configuration(x, iv.elbow, psi, sample.q)) continue;
      for (int i = 0; i < np; ++i) sample.q[i] = A.q[i] + std::remainder(sample.q[i] - A.q[i], 2.0 * std::numbers::pi);
      dense.push_back(sample);
    }
    while (j < out.path.size()) dense.push_back(out.path[j++]);
    out.path = std::move(dense);
    // (the reported cost is the returned path's: its steps' sum with the interpolated samples)
    out.cost = 0.0;
    for (size_t k = 0; k + 1 < out.path.size(); ++k)
      out.cost += rikc_step_cost(chain, criterion, out.path[k].q, out.path[k + 1].q, out.path[k + 1].t - out.path[k].t, scratch);
  }
  for (auto& s : out.path) rikc::actuator_map(chain, s.q, s.phi);
  return out;
}

}  // namespace

RikcRouteDpSeed rikc_route_dp_seed(const arms::RikcSelfMotionManifolds& manifolds, const rikc::TaskManipulationPath& task,
                                   const arms::RikcRoadmap& roadmap, const arms::RikcRoute& route, rikc::Criterion criterion,
                                   bool close, const std::vector<double>& events, const std::vector<double>& at_times,
                                   const RikcRouteDpOptions& options) {
  options.validate();
  std::vector<double> at;
  for (const double a : at_times) at.push_back(std::clamp(a, 0.0, 1.0));
  return route_dp(manifolds, task, roadmap, route, criterion, close, 0.0, 1.0, options.slices, events, at, true, options);
}

RikcRouteDpSeed rikc_route_dp_piece(const arms::RikcSelfMotionManifolds& manifolds, const rikc::TaskManipulationPath& task,
                                    const arms::RikcRoadmap& roadmap, const arms::RikcRoute& route, rikc::Criterion criterion,
                                    double from, double to, int min_slices, const std::vector<double>& events,
                                    const std::vector<double>& at_times, const RikcRouteDpOptions& options) {
  options.validate();
  if (!(from >= 0.0 && from < to && to <= 1.0))
    throw InvalidInput("route " + route.text + ": the DP's piece [" + std::to_string(from) + ", " + std::to_string(to) + "] is not inside [0, 1]");
  const int uniform = std::max({1, min_slices, static_cast<int>(std::ceil(options.slices * (to - from)))});
  return route_dp(manifolds, task, roadmap, route, criterion, false, from, to, uniform, events, at_times, false, options);
}

}  // namespace bb::global
