#include "arms/planar_3r_vsa/rikc_roadmap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/angles.hpp"
#include "core/error.hpp"

namespace bb::arms {

std::string to_string(RikcNodeKind kind) {
  switch (kind) {
    case RikcNodeKind::kStart: return "start";
    case RikcNodeKind::kTerminal: return "terminal";
    case RikcNodeKind::kSingularityBranch: return "singularity branch";
    case RikcNodeKind::kJointLimitBranch: return "joint-limit branch";
    case RikcNodeKind::kPrematureTermination: return "premature termination";
  }
  return "?";
}

namespace {

constexpr double kEndClearance = 1e-6;  // as the sampled class count
constexpr int kBoundSamples = 16;       // samples between a path's inside and the predicted bound
constexpr double kMatchTolerance = 1e-10;
constexpr double kApexWindow = 1e-5;    // a point of Sec. 4.4 this close to a coregular value belongs to its apex
constexpr double kApexReach = 0.1;      // ... and this close in psi (the fold lies at q_c,limit / (2 dq_c/dpsi) from it)
constexpr double kJump = 1e-3;          // a bound of a followed path that jumps farther (rad) marks a change
constexpr double kDeadWidth = 1e-9;     // a followed path this narrow (rad) that still changes is dying
constexpr double kSettle = 1e-7;        // a change of a followed path undone this soon after is none
constexpr double kSettleProbe = 1e-9;   // ... probed this far (rad) past the bound that changed
constexpr double kMaxGallop = 2e-3;
constexpr double kTrailSpacing = 1e-3;  // of an edge's midline samples in t (seeds of the route's paths)     // largest step past a predicted bound (a gap narrower than it can hide)

// A bound of a followed path of width w off its prediction by more than this at every step jumps
// (where it moves smoothly the prediction's error falls as the step squared).
double jump_tolerance(double w) { return std::min(0.3 * w, kJump) + 1e-13; }

Elbow elbow_of(int id) { return id > 4 ? Elbow::kDown : Elbow::kUp; }

std::string number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// One manifold at one time: offsets o = psi - psi_lower in (0, width) name its configurations.
struct Frame {
  double t = 0.0;
  int id = 0;
  TaskVector x;
  RikcManifold manifold;
  [[nodiscard]] double width() const { return manifold.psi_upper - manifold.psi_lower; }
  [[nodiscard]] double offset(double psi) const { return wrap_to_period(psi - manifold.psi_lower, kTwoPi); }
  [[nodiscard]] double psi(double offset) const { return manifold.psi_lower + offset; }
};

// A feasible self-motion path being followed: its bounds [lower, upper] as offsets at time t.
struct Band {
  double t = 0.0;
  int id = 0;
  double lower = 0.0, upper = 0.0;
};

class Follower {
 public:
  Follower(const RikcSelfMotionManifolds& manifolds, const rikc::TaskManipulationPath& task, const RikcRoadmapOptions& options)
      : m_(manifolds), task_(task), o_(options) {}

  [[nodiscard]] Frame frame(double t, int id) const {
    Frame f;
    f.t = t;
    f.id = id;
    task_.evaluate(t, f.x);
    const Vector2 p(f.x[0], f.x[1]);
    m_.require_dexterous(p, t);
    f.manifold = m_.manifold(p, id);
    return f;
  }
  [[nodiscard]] bool feasible(const Frame& f, double offset) const {
    if (!(offset > 0.0 && offset < f.width())) return false;
    JointVector q;
    return m_.configuration(f.x, elbow_of(f.id), f.psi(offset), q) && m_.within_limits(q);
  }
  [[nodiscard]] bool feasible_psi(double t, int id, double psi) const {
    const Frame f = frame(t, id);
    return feasible(f, f.offset(psi));
  }
  /// The nearest feasible psi to psi0 on one side (dir), no farther than reach; NaN if none.
  [[nodiscard]] double nearest_feasible(double t, int id, double psi0, int dir, double reach) const {
    const Frame f = frame(t, id);
    const double o0 = f.offset(psi0);
    for (double d = 1e-10; d <= reach; d *= 1.5)
      if (feasible(f, o0 + dir * d)) return psi0 + dir * d;
    return std::numeric_limits<double>::quiet_NaN();
  }

  // The bound of the feasible path through `from` (feasible) towards dir, expected near `expected`:
  // sampled up to it, then galloping beyond (steps growing from 1e-10 to kMaxGallop: a gap that
  // just opened next to the expected bound is not stepped over), then bisected to the last
  // feasible offset.
  [[nodiscard]] double bound(const Frame& f, double from, int dir, double expected) const {
    double a = from, b = std::numeric_limits<double>::quiet_NaN();
    const double span = (expected - from) * dir;
    if (span > 0.0)
      for (int k = 1; k <= kBoundSamples; ++k) {
        const double x = from + dir * span * k / kBoundSamples;
        if (!feasible(f, x)) {
          b = x;
          break;
        }
        a = x;
      }
    if (std::isnan(b))
      for (double step = 1e-10;; step = std::min(1.25 * step, kMaxGallop)) {
        const double x = a + dir * step;
        if (x <= 0.0 || x >= f.width()) {
          b = dir > 0 ? f.width() : 0.0;
          break;
        }
        if (!feasible(f, x)) {
          b = x;
          break;
        }
        a = x;
      }
    return edge(f, a, b);
  }
  // The last feasible offset between a feasible one (a) and an infeasible one (b), by bisection.
  [[nodiscard]] double edge(const Frame& f, double a, double b) const {
    for (int i = 0; i < 200 && std::abs(b - a) > 1e-15 * std::max(1.0, std::abs(a)); ++i) {
      const double mid = 0.5 * (a + b);
      if (mid == a || mid == b) break;
      (feasible(f, mid) ? a : b) = mid;
    }
    return a;
  }
  [[nodiscard]] bool band_at(const Frame& f, double inside, double lower, double upper, Band& out) const {
    if (!feasible(f, inside)) return false;
    out.t = f.t;
    out.id = f.id;
    out.lower = bound(f, inside, -1, lower);
    out.upper = bound(f, inside, +1, upper);
    return true;
  }
  [[nodiscard]] bool start(const RikcNodeSide& side, Band& out) const {
    const Frame f = frame(side.t, side.manifold);
    const double o = f.offset(side.psi);
    return band_at(f, o, o, o, out);
  }

  enum class Advance { kReached, kDied, kChanged };
  // Follows the band to t_target. Where a bound jumps even at the smallest step (the path splits,
  // merges with another or dies), it stops: b is the path just before, `changed` just after.
  // Each step taken is appended to `trail` (the path's midline, no two points closer than
  // kTrailSpacing in t but the last), where one is given.
  Advance advance(Band& b, double t_target, Band& changed, std::vector<RikcNodeSide>* trail = nullptr) const {
    double dt = std::min(o_.max_step, t_target - b.t);
    double v_lower = 0.0, v_upper = 0.0;
    while (b.t < t_target) {
      const double tn = std::min(b.t + dt, t_target), h = tn - b.t;
      const Frame f = frame(tn, b.id);
      const double pl = b.lower + v_lower * h, pu = b.upper + v_upper * h, w = b.upper - b.lower;
      Band nb;
      bool ok = pl < pu && band_at(f, 0.5 * (pl + pu), pl, pu, nb);
      for (int k = 0; k <= 8 && !ok; ++k) {  // the middle may have fallen into a gap that opened
        const double inside = b.lower + w * k / 8.0;
        ok = band_at(f, inside, b.lower, b.upper, nb);
      }
      const double tolerance = jump_tolerance(w);
      if (ok && std::abs(nb.lower - pl) <= tolerance && std::abs(nb.upper - pu) <= tolerance) {
        v_lower = (nb.lower - b.lower) / h;
        v_upper = (nb.upper - b.upper) / h;
        b = nb;
        if (trail && (trail->empty() || b.t >= t_target || b.t - trail->back().t >= kTrailSpacing))
          trail->push_back({b.id, b.t, f.psi(0.5 * (b.lower + b.upper))});
        dt = std::min(2.0 * dt, o_.max_step);
        continue;
      }
      if (dt > o_.min_step) {
        dt *= 0.25;
        v_lower = v_upper = 0.0;
        continue;
      }
      if (!ok || w < kDeadWidth) return Advance::kDied;  // (a path narrower than kDeadWidth is dying)
      changed = nb;
      return Advance::kChanged;
    }
    return Advance::kReached;
  }

 private:
  const RikcSelfMotionManifolds& m_;
  const rikc::TaskManipulationPath& task_;
  RikcRoadmapOptions o_;
};

}  // namespace

RikcRoadmap rikc_roadmap(const RikcSelfMotionManifolds& manifolds, const rikc::TaskManipulationPath& task,
                         const std::vector<RikcCoregularValue>& coregular, const RikcJointLimitAnalysis& limits,
                         const RikcRoadmapOptions& o) {
  if (!(o.coregular_offset > 0.0 && o.coregular_offset <= 1e-6) || !(o.limit_offset > 0.0 && o.limit_offset <= 1e-4))
    throw InvalidInput("rikc roadmap: need 0 < coregular_offset <= 1e-6 and 0 < limit_offset <= 1e-4");
  if (!(o.probe_offset > 0.0 && o.probe_offset <= 1e-4))
    throw InvalidInput("rikc roadmap: need 0 < probe_offset <= 1e-4, got " + std::to_string(o.probe_offset));
  if (o.end_samples < 16) throw InvalidInput("rikc roadmap: end_samples must be at least 16, got " + std::to_string(o.end_samples));
  if (!(o.min_step > 0.0 && o.min_step < o.max_step && o.max_step <= 0.5))
    throw InvalidInput("rikc roadmap: need 0 < min_step < max_step <= 0.5");
  for (const auto& v : coregular)
    if (!v.tangency && (v.t <= kEndClearance || v.t >= 1.0 - kEndClearance))
      throw InvalidInput("rikc roadmap: a coregular value at the task end (t = " + std::to_string(v.t) + ") is not supported");
  const Follower follow(manifolds, task, o);
  RikcRoadmap out;
  const auto alignment_psi = [&](const RikcCoregularValue& v, double t) {
    TaskVector x;
    task.evaluate(t, x);
    return manifolds.alignment_configuration(Vector2(x[0], x[1]), v.elbow, v.alignment).sum();
  };

  // S and T: the feasible self-motion paths of the task ends
  struct EndPath {
    int node;
    int manifold;
    double lower, upper;  // offsets
  };
  std::vector<EndPath> start_paths, terminal_paths;
  for (const bool at_start : {true, false}) {
    const double t = at_start ? 0.0 : 1.0;
    TaskVector x;
    task.evaluate(t, x);
    const auto paths = manifolds.feasible_paths(x, o.end_samples);
    for (size_t k = 0; k < paths.size(); ++k) {
      const Frame f = follow.frame(t, paths[k].manifold);
      double lo = f.offset(paths[k].lower.psi), hi = f.offset(paths[k].upper.psi);
      if (hi < lo) std::swap(lo, hi);
      RikcRoadmapNode n;
      n.kind = at_start ? RikcNodeKind::kStart : RikcNodeKind::kTerminal;
      n.t = t;
      n.elbow = paths[k].elbow;
      n.source = static_cast<int>(k);
      (at_start ? n.after : n.before) = {paths[k].manifold, t, f.psi(0.5 * (lo + hi))};
      (at_start ? start_paths : terminal_paths).push_back({-1, paths[k].manifold, lo, hi});
      out.nodes.push_back(n);
    }
  }

  // B_cr and C_f: the feasible parts of the branches of q(psi_c)
  // Each coregular value's sides are read at t* -+ its offset: coregular_offset, or beyond the
  // points of Sec. 4.4 next to it on its manifolds (the fold of a compliance limit that vanishes at
  // an infeasible singularity, Sec. 4.6.2's grey circles hiding triangles). Those points are inside the
  // apex's window: the following forks at the crossing instead (see below), no probe is needed.
  const auto within_window = [&](const RikcLimitPoint& p, const RikcCoregularValue& v) {
    return !v.tangency && !v.feasible && p.elbow == v.elbow && (p.manifold == v.manifold_below || p.manifold == v.manifold_above) &&
           std::abs(p.t - v.t) < kApexWindow && std::abs(wrap_angle(p.q.head<3>().sum() - v.psi)) < kApexReach;
  };
  std::vector<double> offsets(coregular.size(), o.coregular_offset);
  for (size_t c = 0; c < coregular.size(); ++c)
    for (const auto* list : {&limits.bifurcations, &limits.terminations})
      for (const auto& p : *list)
        if (within_window(p, coregular[c])) offsets[c] = std::max(offsets[c], 4.0 * std::abs(p.t - coregular[c].t));
  const RikcAlignmentCrossings crossings = rikc_alignment_crossings(manifolds, task, coregular, o.coregular_offset);
  out.unresolved_crossings = crossings.unresolved;
  // At a feasible singularity the kinematic branches are read at psi* -+ s, s as large as the
  // kinematic coregular path at t* stays feasible, and the offset well inside the kinematic regime
  // of the wedge (|psi - psi*| / |t - t*| above 20 times every finite slope u of its branches).
  std::vector<double> kinematic_reach(coregular.size(), 0.0);
  for (size_t c = 0; c < coregular.size(); ++c) {
    const auto& v = coregular[c];
    if (!v.feasible || !v.singularity_located || v.tangency) continue;
    TaskVector x;
    task.evaluate(v.t, x);
    const double psi_a = alignment_psi(v, v.t);
    const auto kinematic_feasible = [&](double reach) {
      for (const int side : {-1, 1}) {
        JointVector q;
        if (!manifolds.configuration(x, v.elbow, psi_a + side * reach, q) || !manifolds.within_limits(q)) return false;
      }
      return true;
    };
    for (double reach = 1e-3; reach >= 1e-7 * (1 - 1e-9); reach /= std::sqrt(10.0))
      if (kinematic_feasible(reach)) {
        kinematic_reach[c] = reach;
        break;
      }
    double slope = 1.0;
    for (const auto& br : crossings.branches)
      if (br.value == static_cast<int>(c)) slope = std::max({slope, std::abs(br.u), std::abs(br.u_far), std::abs(br.u_near)});
    if (kinematic_reach[c] > 0.0) offsets[c] = std::max(1e-13, std::min(offsets[c], kinematic_reach[c] / (20.0 * slope)));
  }
  std::vector<bool> bifurcates(coregular.size(), false);
  for (const auto& br : crossings.branches) {
    const auto& v = coregular[static_cast<size_t>(br.value)];
    const double dc = offsets[static_cast<size_t>(br.value)];
    const RikcNodeSide before{br.from, v.t - dc, alignment_psi(v, v.t - dc) - br.u * dc};
    const RikcNodeSide after{br.to, v.t + dc, alignment_psi(v, v.t + dc) + br.u * dc};
    if (!follow.feasible_psi(before.t, before.manifold, before.psi) || !follow.feasible_psi(after.t, after.manifold, after.psi)) {
      out.inconsistencies.push_back("the q(psi_c) branch of the coregular value at t = " + number(v.t) +
                                    " is not feasible at the middle of its wedge");
      continue;
    }
    if (br.at_singularity) {
      bifurcates[static_cast<size_t>(br.value)] = true;
      RikcRoadmapNode n;
      n.kind = RikcNodeKind::kSingularityBranch;
      n.t = v.t;
      n.elbow = v.elbow;
      n.source = br.value;
      n.branch = br.upper ? "q(psi_c) upper" : "q(psi_c) lower";
      n.before = before;
      n.after = after;
      out.nodes.push_back(n);
    } else {
      out.crossings.push_back({br.value, br.upper, static_cast<int>(&br - crossings.branches.data()), v.t, v.elbow, before, after});
    }
  }
  // ... and the kinematic coregular self-motion path on either side of each feasible singularity
  for (size_t c = 0; c < coregular.size(); ++c) {
    if (!bifurcates[c]) continue;
    const auto& v = coregular[c];
    const double dc = offsets[c];
    for (const int side : {-1, 1}) {
      const int id = side < 0 ? v.manifold_below : v.manifold_above;
      bool placed = false;
      if (const double s = kinematic_reach[c]; s > 0.0) {
        const RikcNodeSide before{id, v.t - dc, alignment_psi(v, v.t - dc) + side * s};
        const RikcNodeSide after{id, v.t + dc, alignment_psi(v, v.t + dc) + side * s};
        if (follow.feasible_psi(before.t, id, before.psi) && follow.feasible_psi(after.t, id, after.psi)) {
        RikcRoadmapNode n;
        n.kind = RikcNodeKind::kSingularityBranch;
        n.t = v.t;
        n.elbow = v.elbow;
        n.source = static_cast<int>(c);
        n.branch = side < 0 ? "kinematic below" : "kinematic above";
        n.before = before;
        n.after = after;
        out.nodes.push_back(n);
        placed = true;
        }
      }
      if (!placed)
        out.inconsistencies.push_back("no feasible kinematic branch " + std::string(side < 0 ? "below" : "above") +
                                      " the feasible singularity at t = " + number(v.t));
    }
  }

  // P: terminations where a feasible path is born or dies (elsewhere two limits meet and the path goes on)
  for (size_t k = 0; k < limits.terminations.size(); ++k) {
    const auto& p = limits.terminations[k];
    const double psi = p.q.head<3>().sum();
    const auto near = [&](double t) {
      if (follow.feasible_psi(t, p.manifold, psi)) return psi;
      const double lo = follow.nearest_feasible(t, p.manifold, psi, -1, 1e-3), hi = follow.nearest_feasible(t, p.manifold, psi, 1, 1e-3);
      return std::isnan(lo) ? hi : std::isnan(hi) ? lo : (psi - lo < hi - psi ? lo : hi);
    };
    double d = o.limit_offset, before = 0.0, after = 0.0;
    for (; d <= 1e-4 * (1 + 1e-9); d *= 4) {
      before = near(p.t - d);
      after = near(p.t + d);
      if (std::isnan(before) != std::isnan(after)) break;
    }
    if (!std::isnan(before) && !std::isnan(after)) {
      ++out.corners;
      continue;
    }
    if (!std::isnan(before)) continue;  // a death: found by following the path that dies
    if (std::isnan(before) && std::isnan(after)) {
      out.inconsistencies.push_back("the termination at t = " + number(p.t) + " on manifold " + std::to_string(p.manifold) +
                                    " has no feasible path next to it");
      continue;
    }
    RikcRoadmapNode n;
    n.kind = RikcNodeKind::kPrematureTermination;
    n.t = p.t;
    n.elbow = p.elbow;
    n.source = static_cast<int>(k);
    n.branch = std::isnan(after) ? "death" : "birth";
    if (std::isnan(after))
      n.before = {p.manifold, p.t - d, before};
    else
      n.after = {p.manifold, p.t + d, after};
    out.nodes.push_back(n);
  }

  // edges: the path after each node followed to the first later node whose path before it is the
  // same. The joint-limit bifurcations (B_r) and deaths (P) it meets are nodes too, followed in turn.
  // Checkpoints on the way: the nodes' paths before them, the C_f crossings, and a probe just after
  // each point of Sec. 4.4 (a split opens inside a path from zero width, unseen by its bounds).
  enum class Mark { kNode, kCrossing, kProbe };
  struct Checkpoint {
    double t;
    int manifold;
    double psi;
    int index;  // node, crossing, or probe
    Mark mark;
  };
  struct Probe {
    double t;  // the listed point's
    int manifold;
    double psi;
  };
  std::vector<Probe> probes;  // every point; probed unless in an apex's window
  std::vector<bool> probed;
  for (const auto* list : {&limits.bifurcations, &limits.terminations})
    for (const auto& p : *list) {
      probes.push_back({p.t, p.manifold, p.q.head<3>().sum()});
      probed.push_back(std::none_of(coregular.begin(), coregular.end(),
                                    [&](const RikcCoregularValue& v) { return within_window(p, v); }));
    }
  std::vector<Checkpoint> checkpoints;
  for (size_t i = 0; i < out.nodes.size(); ++i)
    if (out.nodes[i].before.manifold)
      checkpoints.push_back({out.nodes[i].before.t, out.nodes[i].before.manifold, out.nodes[i].before.psi, static_cast<int>(i), Mark::kNode});
  for (size_t i = 0; i < out.crossings.size(); ++i)
    checkpoints.push_back(
        {out.crossings[i].before.t, out.crossings[i].before.manifold, out.crossings[i].before.psi, static_cast<int>(i), Mark::kCrossing});
  for (size_t i = 0; i < probes.size(); ++i)
    if (probed[i] && probes[i].t + o.probe_offset < 1.0)
      checkpoints.push_back({probes[i].t + o.probe_offset, probes[i].manifold, probes[i].psi, static_cast<int>(i), Mark::kProbe});
  std::stable_sort(checkpoints.begin(), checkpoints.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
  const auto mid_psi = [&](const Band& b) { return follow.frame(b.t, b.id).psi(0.5 * (b.lower + b.upper)); };
  const auto describe = [&](int i) {
    const auto& n = out.nodes[static_cast<size_t>(i)];
    return "from the " + to_string(n.kind) + " at t = " + number(n.t) + ": ";
  };
  // the point of Sec. 4.4 (either list: the classifier calls some fold merges premature) at t
  const auto listed = [&](double t, int manifold) {
    for (const auto& p : probes)
      if (p.manifold == manifold && std::abs(p.t - t) < 1e-5) return &p;
    return static_cast<const Probe*>(nullptr);
  };
  std::vector<int> work;
  for (size_t i = 0; i < out.nodes.size(); ++i)
    if (out.nodes[i].after.manifold) work.push_back(static_cast<int>(i));
  for (size_t w = 0; w < work.size(); ++w) {
    const int a = work[w];
    // a node met by following, the same one whichever path meets it
    const auto add_node = [&](RikcRoadmapNode n, bool follow_it, const RikcRoadmapEdge& way) {
      const int manifold = n.before.manifold ? n.before.manifold : n.after.manifold;
      int i = -1;
      for (size_t k = 0; k < out.nodes.size() && i < 0; ++k) {
        const auto& m = out.nodes[k];
        if (m.kind == n.kind && m.branch == n.branch && std::abs(m.t - n.t) < 1e-9 &&
            (m.before.manifold == manifold || m.after.manifold == manifold))
          i = static_cast<int>(k);
      }
      if (i < 0) {
        i = static_cast<int>(out.nodes.size());
        out.nodes.push_back(std::move(n));
        if (follow_it) work.push_back(i);
      }
      if (i == a) {
        out.inconsistencies.push_back(describe(a) + "its own change is met again after it");
        return;
      }
      out.edges.push_back({a, i, way.via, way.path});
    };
    // the side after a joint-limit node, read probe_offset after the change (right after a fold
    // the bounds move like sqrt(t - t_b) and a gap narrower than the samples hides)
    // a little later than t on a manifold: by `offset`, and no more than a quarter of the way to its next checkpoint
    const auto a_little_later = [&](int manifold, double t, double offset) {
      double t_next = 1.0;
      for (const auto& x : checkpoints)
        if (x.manifold == manifold && x.t > t) {
          t_next = x.t;
          break;
        }
      return t + std::min(offset, 0.25 * (t_next - t));
    };
    const auto later_side = [&](const Band& b) {
      Band later = b, changed;
      if (follow.advance(later, a_little_later(b.id, b.t, o.probe_offset), changed) == Follower::Advance::kReached)
        return RikcNodeSide{b.id, later.t, mid_psi(later)};
      return RikcNodeSide{b.id, b.t, mid_psi(b)};
    };
    // a joint-limit node at t (its source the point of Sec. 4.4 there, if any)
    const auto limit_node = [&](RikcNodeKind kind, double t, int manifold) {
      RikcRoadmapNode n;
      n.kind = kind;
      n.elbow = elbow_of(manifold);
      const Probe* p = listed(t, manifold);
      n.t = t;
      n.source = p ? static_cast<int>(p - probes.data()) : -1;
      if (!p)
        out.inconsistencies.push_back(describe(a) + "the followed path on manifold " + std::to_string(manifold) + " " +
                                      (kind == RikcNodeKind::kPrematureTermination ? "dies" : "splits or merges") + " at t = " +
                                      number(t) + " where the boundary edges found no point");
      return n;
    };
    // the two sides of a split
    const auto split = [&](const Band& before, const Band& lower_side, const Band& upper_side, const RikcRoadmapEdge& way) {
      for (const bool lower : {true, false}) {
        RikcRoadmapNode n = limit_node(RikcNodeKind::kJointLimitBranch, before.t, before.id);
        n.branch = lower ? "lower" : "upper";
        n.before = {before.id, before.t, mid_psi(before)};
        n.after = later_side(lower ? lower_side : upper_side);
        add_node(std::move(n), true, way);
      }
    };
    // a change of the followed path no checkpoint explains: a merge, a split, or a death
    // (false: not explained, the followed path goes on as `after`)
    const auto changed_at = [&](const Band& before, const Band& after, bool died, const RikcRoadmapEdge& way, Band& goes_on) {
      if (died) {
        RikcRoadmapNode n = limit_node(RikcNodeKind::kPrematureTermination, before.t, before.id);
        n.branch = "death";
        n.before = {before.id, before.t, mid_psi(before)};
        add_node(std::move(n), false, way);
        return true;
      }
      const double tolerance = jump_tolerance(before.upper - before.lower);
      const double up = after.upper - before.upper, down = after.lower - before.lower;
      const bool merge = up > tolerance || down < -tolerance;
      {  // a change undone a moment later (the numerics of a limit's tangency) is none: probed just
         // past the old bound (a merge) or the new one (a split)
        const Frame g = follow.frame(a_little_later(before.id, after.t, kSettle), before.id);
        const double past = merge ? (up > tolerance ? before.upper + kSettleProbe : before.lower - kSettleProbe)
                                  : (up < -tolerance ? after.upper + kSettleProbe : after.lower - kSettleProbe);
        const Band& own = merge ? before : after;  // a point of the followed path's own part
        Band settled;
        if (follow.feasible(g, past) != merge && follow.band_at(g, 0.5 * (own.lower + own.upper), before.lower, before.upper, settled)) {
          goes_on = settled;
          return false;
        }
      }
      goes_on = after;
      if (merge) {  // the followed path is the merge's lower or upper side
        RikcRoadmapNode n = limit_node(RikcNodeKind::kJointLimitBranch, before.t, before.id);
        n.branch = up > tolerance ? "lower" : "upper";
        n.before = {before.id, before.t, mid_psi(before)};
        n.after = later_side(after);
        add_node(std::move(n), true, way);
        return true;
      }
      // a split: the followed path goes on as one side, the other is in the part cut off; both read
      // a moment later, when the gap between them is wide enough to bound them at it
      const bool lower_kept = up < -tolerance;
      Frame f = follow.frame(a_little_later(before.id, after.t, kSettle), after.id);
      Band kept;
      if (!follow.band_at(f, 0.5 * (after.lower + after.upper), after.lower, after.upper, kept)) {
        f = follow.frame(after.t, after.id);
        kept = after;
      }
      const double a0 = lower_kept ? kept.upper : before.lower, a1 = lower_kept ? before.upper : kept.lower;
      const double gap = lower_kept ? kept.upper + 1e-12 * std::max(1.0, kept.upper) : kept.lower - 1e-12 * std::max(1.0, kept.lower);
      // looked for from the gap outwards (geometrically: the part may be thin), then uniformly
      std::vector<double> candidates;
      for (double d = 1e-9; d < std::abs(a1 - a0); d *= 1.2) candidates.push_back(lower_kept ? a0 + d : a1 - d);
      for (int k = 1; k < 256; ++k) candidates.push_back(a0 + (a1 - a0) * k / 256.0);
      for (const double inside : candidates) {
        if (!follow.feasible(f, inside)) continue;
        Band other{f.t, after.id, 0.0, 0.0};
        if (lower_kept) {
          other.lower = follow.edge(f, inside, gap);
          other.upper = follow.bound(f, inside, 1, before.upper);
        } else {
          other.lower = follow.bound(f, inside, -1, before.lower);
          other.upper = follow.edge(f, inside, gap);
        }
        split(before, lower_kept ? kept : other, lower_kept ? other : kept, way);
        return true;
      }
      out.inconsistencies.push_back(describe(a) + "a bound of the followed path on manifold " + std::to_string(before.id) +
                                    " jumps inwards at t = " + number(before.t) + " with no part cut off: followed on");
      return false;
    };
    struct State {
      Band band;
      RikcRoadmapEdge way;  // the C_f crossings passed and the midline followed so far
    };
    std::vector<State> states(1);
    if (!follow.start(out.nodes[static_cast<size_t>(a)].after, states[0].band)) {
      out.inconsistencies.push_back(describe(a) + "its path after it is not feasible");
      continue;
    }
    while (!states.empty()) {
      State st = std::move(states.back());
      states.pop_back();
      Band& band = st.band;
      if (st.way.path.empty() || st.way.path.back().t < band.t)
        st.way.path.push_back({band.id, band.t, mid_psi(band)});
      size_t c = static_cast<size_t>(std::upper_bound(checkpoints.begin(), checkpoints.end(), band.t,
                                                      [](double t, const Checkpoint& x) { return t < x.t; }) -
                                     checkpoints.begin());
      for (bool ended = false; !ended;) {
        // the next checkpoint on the followed path's manifold (or the task end)
        while (c < checkpoints.size() && checkpoints[c].manifold != band.id) ++c;
        const double t = c < checkpoints.size() ? checkpoints[c].t : 1.0;
        Band changed;
        const auto reached = follow.advance(band, t, changed, &st.way.path);
        if (reached != Follower::Advance::kReached) {
          Band goes_on;
          if (changed_at(band, changed, reached == Follower::Advance::kDied, st.way, goes_on)) break;
          band = goes_on;  // and on to the same checkpoint
          continue;
        }
        if (c >= checkpoints.size()) {
          out.inconsistencies.push_back(describe(a) + "the followed path on manifold " + std::to_string(band.id) +
                                        " meets no node up to the task end");
          break;
        }
        const Frame f = follow.frame(t, band.id);
        size_t end = c;
        while (end < checkpoints.size() && checkpoints[end].t == t) ++end;
        for (size_t k = c; k < end && !ended; ++k) {
          const auto& x = checkpoints[k];
          if (x.manifold != band.id) continue;
          const double off = f.offset(x.psi);
          if (off < band.lower - kMatchTolerance || off > band.upper + kMatchTolerance) continue;
          if (x.mark == Mark::kProbe) {  // inside the path's bounds: a split if infeasible there
            if (follow.feasible(f, off)) continue;
            const double lo = follow.nearest_feasible(t, band.id, x.psi, -1, off - band.lower);
            const double hi = follow.nearest_feasible(t, band.id, x.psi, 1, band.upper - off);
            if (std::isnan(lo) || std::isnan(hi)) continue;  // a bound's side only: the bounds were not resolved
            const double ol = f.offset(lo), oh = f.offset(hi);
            split(band, {t, band.id, follow.bound(f, ol, -1, band.lower), follow.edge(f, ol, off)},
                  {t, band.id, follow.edge(f, oh, off), follow.bound(f, oh, 1, band.upper)}, st.way);
            ended = true;
          } else if (x.mark == Mark::kCrossing) {
            // C_f: through the apex to the other side of the alignment; and where the path is wider
            // than the branch's wedge, it also goes on beside the apex (the wedge pinches off in a
            // fold of a compliance limit within the offset of t*), from its far bound
            const auto& cr = out.crossings[static_cast<size_t>(x.index)];
            const auto& br = crossings.branches[static_cast<size_t>(cr.branch)];
            const double wedge = 2.0 * std::abs(br.u_far) * (cr.t - band.t) + 1e-9;
            const double near_alignment = std::min(band.lower, f.width() - band.upper);
            const bool at_top = f.width() - band.upper < band.lower;
            if (band.upper - band.lower - near_alignment > 2.0 * wedge) {
              // a point of the path after t*, from its far bound towards the apex
              const Frame g = follow.frame(cr.after.t, band.id);
              const double far = at_top ? band.lower : band.upper, span = band.upper - band.lower - 2.0 * wedge;
              State beside{{}, st.way};
              bool found = false;
              for (int j = 1; j < 256 && !found; ++j) {
                const double from = far + (at_top ? 1 : -1) * span * j / 256.0;
                found = follow.band_at(g, from, from, from, beside.band);
              }
              if (found)
                states.push_back(std::move(beside));
              else
                out.inconsistencies.push_back(describe(a) + "the path beside the apex at t = " + number(cr.t) + " does not go on");
            }
            State across{{}, st.way};
            across.way.via.push_back(x.index);
            if (follow.start(cr.after, across.band))
              states.push_back(std::move(across));
            else
              out.inconsistencies.push_back(describe(a) + "the path after a C_f crossing is not feasible");
            ended = true;
          } else {
            out.edges.push_back({a, x.index, st.way.via, st.way.path});
            ended = true;  // (the other nodes at t whose paths before them hold it are matched too)
            for (size_t j = k + 1; j < end; ++j) {
              const auto& y = checkpoints[j];
              if (y.manifold != band.id || y.mark != Mark::kNode) continue;
              const double oy = f.offset(y.psi);
              if (oy >= band.lower - kMatchTolerance && oy <= band.upper + kMatchTolerance) out.edges.push_back({a, y.index, st.way.via, st.way.path});
            }
          }
        }
        c = end;
      }
    }
  }

  // sorted by t (edges go forward in t: a topological order), labelled
  std::vector<size_t> order(out.nodes.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) { return out.nodes[x].t < out.nodes[y].t; });
  std::vector<int> position(order.size());
  std::vector<RikcRoadmapNode> sorted;
  for (size_t i = 0; i < order.size(); ++i) {
    position[order[i]] = static_cast<int>(i);
    sorted.push_back(std::move(out.nodes[order[i]]));
  }
  out.nodes = std::move(sorted);
  for (auto& e : out.edges) {
    e.from = position[static_cast<size_t>(e.from)];
    e.to = position[static_cast<size_t>(e.to)];
  }
  int ns = 0, nt = 0, nb = 0, nl = 0, np = 0;
  for (size_t i = 0; i < out.nodes.size(); ++i) {
    auto& n = out.nodes[i];
    switch (n.kind) {
      case RikcNodeKind::kStart: n.label = "S" + std::to_string(++ns); break;
      case RikcNodeKind::kTerminal: n.label = "T" + std::to_string(++nt); break;
      case RikcNodeKind::kSingularityBranch: n.label = "B" + std::to_string(++nb); break;
      case RikcNodeKind::kJointLimitBranch: n.label = "L" + std::to_string(++nl); break;
      case RikcNodeKind::kPrematureTermination: n.label = "P" + std::to_string(++np); break;
    }
    if (n.kind == RikcNodeKind::kStart) {
      start_paths[static_cast<size_t>(n.source)].node = static_cast<int>(i);
      out.starts.push_back(static_cast<int>(i));
    }
    if (n.kind == RikcNodeKind::kTerminal) {
      terminal_paths[static_cast<size_t>(n.source)].node = static_cast<int>(i);
      out.terminals.push_back(static_cast<int>(i));
    }
  }

  // routes: the directed paths from each start to each terminal (nodes are in topological order)
  std::vector<std::vector<int>> successors(out.nodes.size());
  for (const auto& e : out.edges) successors[static_cast<size_t>(e.from)].push_back(e.to);
  std::vector<double> ways(out.nodes.size());
  for (const auto& s : start_paths) {
    std::fill(ways.begin(), ways.end(), 0.0);
    ways[static_cast<size_t>(s.node)] = 1.0;
    for (size_t i = static_cast<size_t>(s.node); i < out.nodes.size(); ++i)
      if (ways[i] > 0.0)
        for (const int j : successors[i]) ways[static_cast<size_t>(j)] += ways[i];
    std::vector<double> row;
    std::vector<int> closing;
    const auto elbow = static_cast<size_t>(out.nodes[static_cast<size_t>(s.node)].elbow);
    for (const auto& e : terminal_paths) {
      const double w = ways[static_cast<size_t>(e.node)];
      row.push_back(w);
      out.total += w;
      out.total_by_elbow[elbow] += w;
      if (e.manifold == s.manifold && std::max(e.lower, s.lower) <= std::min(e.upper, s.upper)) {
        out.cyclic += w;
        out.cyclic_by_elbow[elbow] += w;
        closing.push_back(e.node);
      }
    }
    out.routes.push_back(row);
    out.closing_terminals.push_back(closing);
  }
  return out;
}

std::string to_dot(const RikcRoadmap& r) {
  std::ostringstream s;
  s << "digraph rikc_roadmap {\n  rankdir=LR;\n  node [fontname=\"Helvetica\", fontsize=10];\n";
  for (size_t i = 0; i < r.nodes.size(); ++i) {
    const auto& n = r.nodes[i];
    s << "  n" << i << " [label=\"" << n.label << "\", tooltip=\"t = " << number(n.t) << ", " << to_string(n.kind)
      << (n.branch.empty() ? "" : " (" + n.branch + ")") << ", manifolds " << n.before.manifold << " -> " << n.after.manifold << "\"";
    switch (n.kind) {
      case RikcNodeKind::kStart:
      case RikcNodeKind::kTerminal: s << ", shape=circle, style=filled, fillcolor=white"; break;
      case RikcNodeKind::kSingularityBranch: s << ", shape=circle, style=filled, fillcolor=black, fontcolor=white"; break;
      case RikcNodeKind::kJointLimitBranch: s << ", shape=circle, style=filled, fillcolor=gray60"; break;
      case RikcNodeKind::kPrematureTermination: s << ", shape=circle, style=filled, fillcolor=white, xlabel=\"x\""; break;
    }
    s << ", t=" << number(n.t) << ", elbow=\"" << to_string(n.elbow) << "\"];\n";
  }
  for (const auto& e : r.edges) {
    s << "  n" << e.from << " -> n" << e.to;
    if (!e.via.empty()) {
      s << " [label=\"";
      for (size_t k = 0; k < e.via.size(); ++k)
        s << (k ? "," : "") << "C" << e.via[k] + 1;
      s << "\"]";
    }
    s << ";\n";
  }
  s << "}\n";
  return s.str();
}

}  // namespace bb::arms
