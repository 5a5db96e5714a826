#include "arms/planar_3r_vsa/surface_classes.hpp"

#include "arms/planar_3r_vsa/rikc_alignment_crossings.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace bb::arms {

namespace {

constexpr double kEndClearance = 1e-6;  // a coregular value this close to a task end is refused (> 10 apex_min)
constexpr int kWedgeSamples = 9;         // extra samples across a thin wedge, geometric in u
constexpr int kHintSamples = 24;         // extra samples about a neighbouring slice's run
constexpr int kResamples = 3;            // a slice is sampled again about its neighbours at most this often

// A run of feasible samples on one strip (elbow, manifold) at one of its times; [lower, upper] its
// sigma range extended half-way to the infeasible neighbours.
struct Run {
  double lower = 0.0, upper = 0.0;
};

struct Slice {
  std::vector<Run> runs;
  int resampled = 0;  // times sampled again about a neighbour's runs
};

struct Strip {
  Elbow elbow = Elbow::kUp;
  int id = 0;
  std::vector<double> times;
  std::vector<std::vector<Run>> runs;  // per time
  std::vector<double> bracketed;       // per time k: its coregular time in (times[k], times[k+1]), or -1
  std::vector<double> events;          // the times of its coregular values
};

std::vector<double> sigma_samples(const SurfaceClassOptions& o) {
  std::vector<double> s;
  const int geometric = static_cast<int>(std::ceil(std::log10(o.sigma_split / o.sigma_min) * o.sigma_per_decade));
  for (int i = 0; i < geometric; ++i) s.push_back(o.sigma_min * std::pow(10.0, static_cast<double>(i) / o.sigma_per_decade));
  for (int i = 0; i < o.sigma_uniform; ++i)
    s.push_back(o.sigma_split + (1.0 - 2.0 * o.sigma_split) * i / (o.sigma_uniform - 1));
  for (int i = geometric - 1; i >= 0; --i)
    s.push_back(1.0 - o.sigma_min * std::pow(10.0, static_cast<double>(i) / o.sigma_per_decade));
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  return s;
}

double sigma_of(const RikcManifold& m, double psi) {
  return wrap_to_period(psi - m.psi_lower, kTwoPi) / (m.psi_upper - m.psi_lower);
}

bool overlaps(const Run& a, const Run& b) { return std::max(a.lower, b.lower) <= std::min(a.upper, b.upper); }

// Whether two consecutive slices of a strip are too far apart for overlap to mean connection: the
// runs must pair off one to one by overlap.
bool needs_refinement(const Slice& sa, const Slice& sb) {
  const auto& a = sa.runs;
  const auto& b = sb.runs;
  if (a.size() != b.size()) return true;
  for (size_t i = 0; i < a.size(); ++i) {
    int partners = 0;
    for (const Run& r : b) partners += overlaps(a[i], r) ? 1 : 0;
    if (partners != 1 || !overlaps(a[i], b[i])) return true;
  }
  return false;
}

}  // namespace

SurfaceClasses surface_classes(const RikcSelfMotionManifolds& manifolds, const rikc::TaskManipulationPath& task,
                               const std::vector<RikcCoregularValue>& coregular, const SurfaceClassOptions& o) {
  if (o.times < 2) throw InvalidInput("surface classes: times must be at least 2, got " + std::to_string(o.times));
  if (o.sigma_uniform < 2 || o.sigma_per_decade < 1)
    throw InvalidInput("surface classes: sigma_uniform must be at least 2 and sigma_per_decade at least 1");
  if (!(o.sigma_min > 0.0 && o.sigma_min < o.sigma_split && o.sigma_split < 0.5))
    throw InvalidInput("surface classes: need 0 < sigma_min < sigma_split < 0.5");
  if (!(o.apex_ratio > 1.0) || !(o.apex_min > 0.0 && o.apex_min < 1e-2) || !(o.refine_min > 0.0))
    throw InvalidInput("surface classes: need apex_ratio > 1, 0 < apex_min < 0.01 and refine_min > 0");
  const std::vector<double> sigma = sigma_samples(o);
  const auto point = [&](double t) {
    TaskVector x;
    task.evaluate(t, x);
    return x;
  };
  const auto alignment_psi = [&](const RikcCoregularValue& v, double t) {
    const TaskVector x = point(t);
    return manifolds.alignment_configuration(Vector2(x[0], x[1]), v.elbow, v.alignment).sum();
  };

  // the coregular values a path can cross at, each feasible branch of q(psi_c) a wedge
  struct Branch : RikcCrossingBranch {
    double reach = 0.0;  // how far from t* the geometric slices go
  };
  std::vector<double> events;
  for (const auto& v : coregular) {
    if (v.tangency) continue;
    if (v.t <= kEndClearance || v.t >= 1.0 - kEndClearance)
      throw InvalidInput("surface classes: a coregular value at the task end (t = " + std::to_string(v.t) + ") is not supported");
    events.push_back(v.t);
  }
  const RikcAlignmentCrossings crossings = rikc_alignment_crossings(manifolds, task, coregular, o.apex_min);
  std::vector<Branch> branches;
  for (const auto& br : crossings.branches)
    branches.push_back({br});
  const int dropped = crossings.unresolved;
  std::sort(events.begin(), events.end());
  events.erase(std::unique(events.begin(), events.end()), events.end());
  for (auto& br : branches) {
    const double t = coregular[static_cast<size_t>(br.value)].t;
    const auto e = std::lower_bound(events.begin(), events.end(), t);
    double gap = std::min(t, 1.0 - t);
    if (e != events.begin()) gap = std::min(gap, t - *(e - 1));
    if (e + 1 != events.end()) gap = std::min(gap, *(e + 1) - t);
    br.reach = std::min(0.45 * gap, 1.0 / (o.times - 1));
  }

  // one strip per manifold, sampled at its own times
  std::vector<Strip> strips;
  for (const Elbow elbow : {Elbow::kUp, Elbow::kDown})
    for (int m = 1; m <= 4; ++m) strips.push_back({elbow, m + (elbow == Elbow::kDown ? 4 : 0), {}, {}, {}, {}});
  const auto sample = [&](const Strip& s, double t, std::initializer_list<const std::vector<Run>*> hints) {
    const TaskVector x = point(t);
    const Vector2 p(x[0], x[1]);
    manifolds.require_dexterous(p, t);
    const RikcManifold mf = manifolds.manifold(p, s.id);
    // a thin wedge (a narrow branch of q(psi_c)) can fall between the sigma samples: sample across it
    std::vector<double> grid = sigma;
    for (const auto& br : branches) {
      const auto& v = coregular[static_cast<size_t>(br.value)];
      if (v.elbow != s.elbow || br.u_far == 0.0 || br.u_near == 0.0) continue;  // a wide wedge: the grid resolves it
      const bool before = t < v.t;
      if ((before ? br.from : br.to) != s.id || std::abs(t - v.t) > 1.01 * br.reach) continue;
      const double psi_a = manifolds.alignment_configuration(p, v.elbow, v.alignment).sum();
      for (int k = -1; k <= kWedgeSamples; ++k) {
        const double u = br.u_near * std::pow(br.u_far / br.u_near, static_cast<double>(k) / (kWedgeSamples - 1));
        const double sg = sigma_of(mf, psi_a + u * (t - v.t));
        if (sg > 0.0 && sg < 1.0) grid.push_back(sg);
      }
    }
    // runs of a neighbouring slice: sample finely about each, so a band thinner than the sigma
    // grid is followed from slice to slice instead of lost between two samples
    for (const auto* hint : hints)
      if (hint)
        for (const Run& r : *hint) {
          const double w = std::max(r.upper - r.lower, 1e-14);
          for (int k = 0; k <= kHintSamples; ++k) {
            const double sg = r.lower - w + 3.0 * w * k / kHintSamples;
            if (sg > 0.0 && sg < 1.0) grid.push_back(sg);
          }
        }
    if (grid.size() > sigma.size()) {
      std::sort(grid.begin(), grid.end());
      grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
    }
    const int m = static_cast<int>(grid.size());
    Slice out;
    int start = -1;
    for (int j = 0; j <= m; ++j) {
      bool ok = false;
      if (j < m) {
        JointVector q;
        ok = manifolds.configuration(x, s.elbow, mf.psi_lower + grid[static_cast<size_t>(j)] * (mf.psi_upper - mf.psi_lower), q) &&
             manifolds.within_limits(q);
      }
      if (ok && start < 0) start = j;
      if (!ok && start >= 0) {
        out.runs.push_back({start == 0 ? 0.0 : 0.5 * (grid[static_cast<size_t>(start - 1)] + grid[static_cast<size_t>(start)]),
                            j == m ? 1.0 : 0.5 * (grid[static_cast<size_t>(j - 1)] + grid[static_cast<size_t>(j)])});
        start = -1;
      }
    }
    return out;
  };
  long total_slices = 0;
  int at_limit = 0;
  std::vector<SurfaceClasses::Event> surface_events;
  for (Strip& s : strips) {
    std::vector<double> times;
    for (int k = 0; k < o.times; ++k) {
      const double t = static_cast<double>(k) / (o.times - 1);
      if (std::none_of(events.begin(), events.end(), [&](double e) { return std::abs(t - e) < 10 * o.apex_min; })) times.push_back(t);
    }
    for (const auto& br : branches) {
      const auto& v = coregular[static_cast<size_t>(br.value)];
      if (v.elbow != s.elbow || (v.manifold_below != s.id && v.manifold_above != s.id)) continue;
      // geometric slices finer than the wedge, so consecutive cross-sections overlap
      // (floored: a wedge thinner than that is followed by the hint samples and the bisection)
      const double rho = std::max(1.0 + 1.0 / 64, std::min(o.apex_ratio, 1.0 + 0.3 * (br.ratio - 1.0)));
      for (double d = br.reach; d > o.apex_min; d /= rho) {
        times.push_back(v.t - d);
        times.push_back(v.t + d);
      }
    }
    for (const auto& v : coregular)
      if (!v.tangency && v.elbow == s.elbow && (v.manifold_below == s.id || v.manifold_above == s.id)) {
        times.push_back(v.t - o.apex_min);
        times.push_back(v.t + o.apex_min);
      }
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end(), [](double a, double b) { return b - a < 1e-15; }), times.end());
    std::vector<Slice> runs;
    for (size_t k = 0; k < times.size(); ++k) runs.push_back(sample(s, times[k], {k ? &runs[k - 1].runs : nullptr}));
    for (size_t k = times.size() - 1; k-- > 0;)  // and backwards, for bands that are born
      if (needs_refinement(runs[k], runs[k + 1]))
        runs[k] = sample(s, times[k], {&runs[k + 1].runs, &runs[k].runs, k ? &runs[k - 1].runs : nullptr});
    // refine where the slices are too far apart, but never across a coregular value
    // the coregular values of this strip: the alignment it can cross (the others are regular here)
    for (const auto& v : coregular)
      if (!v.tangency && v.elbow == s.elbow && (v.manifold_below == s.id || v.manifold_above == s.id)) s.events.push_back(v.t);
    const auto brackets_event = [&](double a, double b) {
      return std::any_of(s.events.begin(), s.events.end(), [&](double e) { return a < e && e < b; });
    };
    int unrefined = 0;
    for (bool changed = true; changed;) {
      changed = false;
      unrefined = 0;
      std::vector<size_t> split;  // pairs (k, k + 1) to bisect
      for (size_t k = 0; k + 1 < times.size(); ++k) {
        if (brackets_event(times[k], times[k + 1]) || !needs_refinement(runs[k], runs[k + 1])) continue;
        // each slice sampled about the other's runs first (a band that moved more than its width),
        // at most kResamples times each so the passes end
        if (runs[k].resampled < kResamples && runs[k + 1].resampled < kResamples) {
          const int ra = runs[k].resampled, rb = runs[k + 1].resampled;
          runs[k + 1] = sample(s, times[k + 1], {&runs[k].runs, &runs[k + 1].runs});
          runs[k] = sample(s, times[k], {&runs[k + 1].runs, &runs[k].runs});
          runs[k].resampled = ra + 1;
          runs[k + 1].resampled = rb + 1;
          if (!needs_refinement(runs[k], runs[k + 1])) {
            changed = true;
            continue;
          }
        }
        if (times[k + 1] - times[k] > o.refine_min && static_cast<long>(times.size() + split.size()) < o.max_slices)
          split.push_back(k);
        else
          ++unrefined;
      }
      if (split.empty()) continue;
      changed = true;
      std::vector<double> new_times;
      std::vector<Slice> new_runs;
      size_t next = 0;
      for (size_t k = 0; k < times.size(); ++k) {
        new_times.push_back(times[k]);
        new_runs.push_back(std::move(runs[k]));
        if (next < split.size() && split[next] == k) {
          const double mid = 0.5 * (times[k] + times[k + 1]);
          new_times.push_back(mid);
          new_runs.push_back(sample(s, mid, {&new_runs.back().runs, &runs[k + 1].runs}));
          ++next;
        }
      }
      times.swap(new_times);
      runs.swap(new_runs);
    }
    at_limit += unrefined;
    for (size_t k = 0; k + 1 < times.size(); ++k)
      if (!brackets_event(times[k], times[k + 1]) && needs_refinement(runs[k], runs[k + 1]))
        surface_events.push_back({0.5 * (times[k] + times[k + 1]), s.elbow, s.id, static_cast<int>(runs[k].runs.size()),
                          static_cast<int>(runs[k + 1].runs.size())});
    s.times = std::move(times);
    for (auto& sl : runs) s.runs.push_back(std::move(sl.runs));
    s.bracketed.assign(s.times.size(), -1.0);
    for (size_t k = 0; k + 1 < s.times.size(); ++k)
      for (const double e : s.events)
        if (s.times[k] < e && e < s.times[k + 1]) s.bracketed[k] = e;
    total_slices += static_cast<long>(s.times.size());
  }

  // the graph: every run a node, ordered by time
  struct Node {
    int strip, slice, run;
    double t;
  };
  std::vector<Node> nodes;
  std::vector<std::vector<int>> index(strips.size());  // first node of each slice, per strip
  for (size_t si = 0; si < strips.size(); ++si) {
    const Strip& s = strips[si];
    for (size_t k = 0; k < s.times.size(); ++k) {
      index[si].push_back(static_cast<int>(nodes.size()));
      for (size_t r = 0; r < s.runs[k].size(); ++r)
        nodes.push_back({static_cast<int>(si), static_cast<int>(k), static_cast<int>(r), s.times[k]});
    }
  }
  const auto node_of = [&](size_t si, size_t k, size_t r) { return index[si][k] + static_cast<int>(r); };
  std::vector<std::vector<int>> successors(nodes.size());
  const auto feasible_between = [&](double t, const Strip& s, double lo, double hi) {
    const TaskVector x = point(t);
    const RikcManifold mf = manifolds.manifold(Vector2(x[0], x[1]), s.id);
    std::vector<double> probe{lo, hi, 0.5 * (lo + hi)};
    for (const double sg : sigma)
      if (sg > lo && sg < hi) probe.push_back(sg);
    return std::any_of(probe.begin(), probe.end(), [&](double sg) {
      JointVector q;
      return manifolds.configuration(x, s.elbow, mf.psi_lower + sg * (mf.psi_upper - mf.psi_lower), q) && manifolds.within_limits(q);
    });
  };
  for (size_t si = 0; si < strips.size(); ++si) {
    const Strip& s = strips[si];
    for (size_t k = 0; k + 1 < s.times.size(); ++k)
      for (size_t a = 0; a < s.runs[k].size(); ++a)
        for (size_t b = 0; b < s.runs[k + 1].size(); ++b) {
          const Run& A = s.runs[k][a];
          const Run& B = s.runs[k + 1][b];
          if (!overlaps(A, B)) continue;
          // across a coregular value only where the overlap is feasible at t* itself (not pinched)
          if (s.bracketed[k] >= 0.0 &&
              !feasible_between(s.bracketed[k], s, std::max(A.lower, B.lower), std::min(A.upper, B.upper)))
            continue;
          successors[static_cast<size_t>(node_of(si, k, a))].push_back(node_of(si, k + 1, b));
        }
  }

  SurfaceClasses out;
  out.slices = static_cast<int>(total_slices);
  out.runs = static_cast<int>(nodes.size());
  out.refined_to_limit = at_limit;
  out.unresolved = dropped;
  std::sort(surface_events.begin(), surface_events.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
  out.events = std::move(surface_events);
  // the run of a strip at the slice just before (or after) t containing psi
  const auto run_at = [&](size_t si, double t, bool before, double psi) {
    const Strip& s = strips[si];
    const auto it = std::upper_bound(s.times.begin(), s.times.end(), t);
    if (before ? it == s.times.begin() : it == s.times.end()) return -1;
    const size_t k = static_cast<size_t>(it - s.times.begin()) - (before ? 1 : 0);
    const TaskVector x = point(s.times[k]);
    const Vector2 p(x[0], x[1]);
    if (manifolds.manifold_id(p, s.elbow, psi) != s.id) return -1;
    const double sg = sigma_of(manifolds.manifold(p, s.id), psi);
    for (size_t r = 0; r < s.runs[k].size(); ++r)
      if (sg >= s.runs[k][r].lower && sg <= s.runs[k][r].upper) return node_of(si, k, r);
    return -1;
  };
  for (const auto& br : branches) {
    const auto& v = coregular[static_cast<size_t>(br.value)];
    const size_t from_strip = static_cast<size_t>(br.from - 1), to_strip = static_cast<size_t>(br.to - 1);
    const auto wedge = [&](size_t si, bool before) {
      const Strip& s = strips[si];
      const auto it = std::upper_bound(s.times.begin(), s.times.end(), v.t);
      if (before ? it == s.times.begin() : it == s.times.end()) return -1;
      const double t = before ? *(it - 1) : *it;
      return run_at(si, v.t, before, alignment_psi(v, t) + br.u * (t - v.t));
    };
    SurfaceCrossing crossing{br.value, br.upper, br.psi_c, wedge(from_strip, true), wedge(to_strip, false)};
    if (crossing.from >= 0 && crossing.to >= 0) {
      auto& succ = successors[static_cast<size_t>(crossing.from)];
      if (std::find(succ.begin(), succ.end(), crossing.to) == succ.end()) succ.push_back(crossing.to);
    } else {
      ++out.unresolved;
    }
    out.crossings.push_back(crossing);
  }

  // count the directed paths from every run at t = 0, in time order
  std::vector<int> order(nodes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return nodes[static_cast<size_t>(a)].t < nodes[static_cast<size_t>(b)].t; });
  std::vector<int> first, last;
  for (size_t i = 0; i < nodes.size(); ++i) {
    const Node& nd = nodes[i];
    const Strip& s = strips[static_cast<size_t>(nd.strip)];
    if (nd.slice == 0 && s.times.front() == 0.0) first.push_back(static_cast<int>(i));
    if (nd.slice + 1 == static_cast<int>(s.times.size()) && s.times.back() == 1.0) last.push_back(static_cast<int>(i));
  }
  const auto end_run = [&](int i) {
    const Node& nd = nodes[static_cast<size_t>(i)];
    const Strip& s = strips[static_cast<size_t>(nd.strip)];
    const Run& r = s.runs[static_cast<size_t>(nd.slice)][static_cast<size_t>(nd.run)];
    return SurfaceClasses::EndRun{s.elbow, s.id, r.lower, r.upper};
  };
  for (const int e : last) out.ends.push_back(end_run(e));
  std::vector<double> ways(nodes.size());
  for (const int st : first) {
    const auto S = end_run(st);
    out.starts.push_back(S);
    std::fill(ways.begin(), ways.end(), 0.0);
    ways[static_cast<size_t>(st)] = 1.0;
    for (const int a : order)
      if (ways[static_cast<size_t>(a)] > 0.0)
        for (const int b : successors[static_cast<size_t>(a)]) ways[static_cast<size_t>(b)] += ways[static_cast<size_t>(a)];
    std::vector<double> row;
    for (const int e : last) {
      const double w = ways[static_cast<size_t>(e)];
      const auto E = end_run(e);
      row.push_back(w);
      out.total += w;
      out.total_by_elbow[static_cast<size_t>(S.elbow)] += w;
      if (E.elbow == S.elbow && E.manifold == S.manifold && std::max(E.sigma_lower, S.sigma_lower) <= std::min(E.sigma_upper, S.sigma_upper)) {
        out.cyclic += w;
        out.cyclic_by_elbow[static_cast<size_t>(S.elbow)] += w;
      }
    }
    out.routes.push_back(row);
  }
  return out;
}

}  // namespace bb::arms
