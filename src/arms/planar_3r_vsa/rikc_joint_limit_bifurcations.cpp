#include "arms/planar_3r_vsa/rikc_joint_limit_bifurcations.hpp"

#include "core/angles.hpp"

#include <algorithm>
#include <cmath>

#include "rikc/forward_map.hpp"

namespace bb::arms {

namespace {

constexpr double kSameTime = 1e-5;           // two edge ends this close in t ...
constexpr double kSameConfiguration = 1e-3;  // ... and in every coordinate are one point
constexpr double kStartTolerance = 1e-9;     // a start misses its task point and limits by at most this

// The limit-bounded ends of the feasible self-motion paths of x(t).
void kinematic_starts(const RikcSelfMotionManifolds& m, const rikc::TaskManipulationPath& task, double t,
                      BoundaryEdgeStart::Set set, int coregular, std::vector<BoundaryEdgeStart>& out) {
  TaskVector x;
  task.evaluate(t, x);
  m.require_dexterous(Vector2(x[0], x[1]), t);
  for (const auto& path : m.feasible_paths(x))
    for (const RikcPathBound& b : {path.lower, path.upper}) {
      if (b.coordinate < 0) continue;  // runs into the alignment (the apex)
      BoundaryEdgeStart s;
      s.set = set;
      s.coregular = coregular;
      s.t = t;
      if (!m.configuration(x, path.elbow, b.psi, s.q)) continue;
      s.coordinate = b.coordinate;
      s.upper = b.at_upper_limit;
      s.manifold = path.manifold;
      s.elbow = path.elbow;
      out.push_back(s);
    }
}

}  // namespace

RikcJointLimitAnalysis rikc_joint_limit_bifurcations(const RikcSelfMotionManifolds& m, const rikc::TaskManipulationPath& task,
                                                     const std::vector<RikcCoregularValue>& coregular,
                                                     const feasible::BoundaryEdgeOptions& options) {
  const auto& chain = m.chain();
  std::vector<BoundaryEdgeStart> starts;
  kinematic_starts(m, task, 0.0, BoundaryEdgeStart::Set::kStart, -1, starts);
  kinematic_starts(m, task, 1.0, BoundaryEdgeStart::Set::kTerminal, -1, starts);
  for (size_t c = 0; c < coregular.size(); ++c) {
    const auto& v = coregular[c];
    if (v.tangency) continue;
    kinematic_starts(m, task, v.t, BoundaryEdgeStart::Set::kCoregular, static_cast<int>(c), starts);
    // the bounds of q(psi_c) (4.11)-(4.13): which coordinate saturates at each
    const int ck = 3 + v.independent, ci = 3 + v.aligned_i, cj = 3 + v.aligned_j;
    if (v.independent_compliance < chain.lower_limit(ck) || v.independent_compliance > chain.upper_limit(ck)) continue;
    if (!(v.psi_c_min < v.psi_c_max)) continue;
    const double qcc = v.combined_compliance;
    for (const bool at_max : {false, true}) {
      BoundaryEdgeStart s;
      s.set = BoundaryEdgeStart::Set::kCoregular;
      s.coregular = static_cast<int>(c);
      s.compliance_self_motion = true;
      s.t = v.t;
      const double psi_c = at_max ? v.psi_c_max : v.psi_c_min;
      s.q = compliance_self_motion(v, psi_c);
      const double by_i = (at_max ? chain.upper_limit(ci) : chain.lower_limit(ci)) / qcc;  // (4.11)
      s.coordinate = std::abs(psi_c - by_i) <= 1e-12 * std::max(1.0, std::abs(psi_c)) ? ci : cj;
      s.upper = s.coordinate == ci ? at_max : !at_max;  // (4.12): q_cj falls as psi_c rises
      s.elbow = v.elbow;
      starts.push_back(s);
    }
  }

  // a start the planner accepts: on the task to 1e-9 and within the limits but for rounding
  const auto start_is_valid = [&](const BoundaryEdgeStart& s) {
    TaskVector x, f;
    task.evaluate(s.t, x);
    rikc::forward_map(chain, task.space(), s.q, f);
    if ((f - x).norm() > kStartTolerance) return false;
    for (int i = 0; i < chain.joint_coordinates(); ++i)
      if (s.q[i] < chain.lower_limit(i) - kStartTolerance || s.q[i] > chain.upper_limit(i) + kStartTolerance) return false;
    return true;
  };
  RikcJointLimitAnalysis out;
  for (const auto& s : starts)
    for (const bool forward : {true, false}) {
      if ((s.set == BoundaryEdgeStart::Set::kStart && !forward) || (s.set == BoundaryEdgeStart::Set::kTerminal && forward)) continue;
      if ((forward && s.t >= 1.0) || (!forward && s.t <= 0.0)) continue;
      if (!start_is_valid(s)) {  // next to an apex the closed form is ill-conditioned
        ++out.skipped_starts;
        continue;
      }
      out.edges.push_back({s, forward, feasible::plan_boundary_edge(chain, task, s.t, s.q, s.coordinate, s.upper, forward, options)});
    }

  // the unique end points
  for (size_t e = 0; e < out.edges.size(); ++e) {
    const auto& r = out.edges[e].result;
    if (r.end == feasible::BoundaryEdgeEnd::kTaskEnd || r.edge.samples.empty()) continue;
    const JointVector& q = r.edge.samples.back().q;
    auto& points = r.end == feasible::BoundaryEdgeEnd::kJointLimitBifurcation ? out.bifurcations : out.terminations;
    auto same = std::find_if(points.begin(), points.end(), [&](const RikcLimitPoint& p) {
      JointVector d = p.q - q;
      for (int i = 0; i < 3; ++i) d[i] = wrap_angle(d[i]);  // kinematic angles: the same point a turn apart
      return std::abs(p.t - r.t_end) < kSameTime && d.cwiseAbs().maxCoeff() < kSameConfiguration;
    });
    if (same == points.end()) {
      RikcLimitPoint p;
      p.t = r.t_end;
      p.q = q;
      p.elbow = std::sin(q[1]) < 0.0 ? Elbow::kUp : Elbow::kDown;
      TaskVector x;
      task.evaluate(p.t, x);
      p.manifold = m.manifold_id(Vector2(x[0], x[1]), p.elbow, q.head<3>().sum());
      p.end = r.end;
      points.push_back(p);
      same = points.end() - 1;
    }
    same->edges.push_back(static_cast<int>(e));
  }
  for (auto* points : {&out.bifurcations, &out.terminations})
    std::sort(points->begin(), points->end(), [](const RikcLimitPoint& a, const RikcLimitPoint& b) { return a.t < b.t; });
  return out;
}

}  // namespace bb::arms
