#include "roadmap/roadmap_builder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "selfmotion/singular_branches.hpp"

namespace bb::roadmap {
namespace {

TaskVector task_point(const rikc::TaskManipulationPath& task, double t) {
  TaskVector x;
  task.evaluate(t, x);
  return x;
}

std::vector<int> identity(int n) {
  std::vector<int> m(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) m[static_cast<size_t>(i)] = i;
  return m;
}

// The path of `nodes` nearest to q (angles modulo 2 pi), and the distance.
int nearest_path(const std::vector<selfmotion::SelfMotionPath>& nodes, const JointVector& q, double* distance) {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t b = 0; b < nodes.size(); ++b) {
    const double d = nodes[b].project(q).distance;
    if (d < best_d) best_d = d, best = static_cast<int>(b);
  }
  if (distance) *distance = best_d;
  return best;
}

// The node a free instantaneous path from (t_from, q) reaches at t_to, by nearest node path.
int carried_to(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task, rikc::Criterion criterion,
               double t_from, const JointVector& q, double t_to, const std::vector<selfmotion::SelfMotionPath>& nodes) {
  instant::InstantaneousOptions o;
  o.criterion = criterion;
  o.t_start = t_from;
  o.t_stop = t_to;
  instant::InstantaneousPlanner planner(chain, task, o);
  const auto r = planner.plan(q);
  if (!r.completed())
    throw InvalidInput("roadmap: an instantaneous path from t = " + std::to_string(t_from) + " to " + std::to_string(t_to) +
                       " used to match node labels ended early: " + r.message);
  return nearest_path(nodes, r.samples.back().q, nullptr);
}

// The local label of a fixed end configuration q on the self-motion at x (subtask_roadmap.hpp): with
// w = 2 whether it lies on the manifold of connection path A (0) or of B (1); with w = 1 whether it
// lies on the arc from A to B in the orientation of the trace (0) or on the arc from B to A (1).
// Why a search found too few manifolds (issue 12): without joint limits, the reason is the search;
// with them, the unlimited manifolds are sampled to tell an infeasible task point (no sample within
// the limits: the limit that excludes the most is named) from manifolds the limits cut open (the
// closed-manifold roadmap of Ch. 3 does not apply there).
std::string limits_verdict(const rikc::PlanarChain& chain, rikc::TaskSpace space, const selfmotion::TraceOptions& trace,
                           const TaskVector& x, const selfmotion::ManifoldSearchOptions& search) {
  const int n = chain.joint_coordinates();
  bool limited = false;
  auto params = chain.parameters();
  for (auto& l : params.joint_limits) limited = limited || l.has_value(), l.reset();
  if (!limited) return " (raise bb.roadmap_seeds)";
  const rikc::PlanarChain unlimited(params);
  selfmotion::SelfMotionTracer tracer(unlimited, space, trace);
  const auto manifolds = selfmotion::find_self_motion_paths(tracer, x, search);
  constexpr int kSamples = 256;
  long samples = 0, feasible = 0;
  std::vector<long> outside(static_cast<size_t>(n), 0);
  for (const auto& m : manifolds)
    for (int j = 0; j < kSamples; ++j) {
      JointVector q = m.configuration(m.lower_bound() + m.length() * j / kSamples);
      bool in = true;
      for (int i = 0; i < n; ++i) {
        const double lo = chain.lower_limit(i);
        if (i < chain.kinematic_joints() && std::isfinite(lo)) {  // an angle: its turn nearest the limits
          q[i] = lo + std::fmod(q[i] - lo, 2 * std::numbers::pi);
          if (q[i] < lo) q[i] += 2 * std::numbers::pi;
        }
        if (q[i] < lo || q[i] > chain.upper_limit(i)) ++outside[static_cast<size_t>(i)], in = false;
      }
      ++samples, feasible += in;
    }
  if (samples == 0) return " (raise bb.roadmap_seeds)";
  if (feasible == 0) {
    const int worst = static_cast<int>(std::max_element(outside.begin(), outside.end()) - outside.begin());
    return ": the task is infeasible there, no configuration realising it lies within the joint limits (" +
           chain.coordinate_name(worst) + " in [" + std::to_string(chain.lower_limit(worst)) + ", " +
           std::to_string(chain.upper_limit(worst)) + "] excludes " + std::to_string(100 * outside[static_cast<size_t>(worst)] / samples) +
           "% of " + std::to_string(samples) + " sampled self-motion configurations)";
  }
  return ": the joint limits cut its self-motion manifolds open (" + std::to_string(100 * feasible / samples) +
         "% of the sampled configurations lie within them); the bb-roadmap of Ch. 3 needs closed manifolds";
}

int fixed_end_label(selfmotion::SelfMotionTracer& tracer, const BifurcationModel& model, int sheet, int w,
                    const TaskVector& x, const JointVector& q, const std::string& key) {
  const auto m = tracer.trace(x, model.connection_configuration(sheet, 0, x));
  if (!m.closed())
    throw InvalidInput(key + ": the self-motion through connection path A at the fixed " + key + " is not closed");
  constexpr double kOn = 1e-6;
  const auto pq = m.project(q);
  if (w == 2) {
    if (pq.distance < kOn) return 0;
    const auto mb = tracer.trace(x, model.connection_configuration(sheet, 1, x));
    if (mb.project(q).distance < kOn) return 1;
    throw InvalidInput(key + ": the fixed configuration lies on neither self-motion manifold of its task point");
  }
  if (pq.distance > kOn) throw InvalidInput(key + ": the fixed configuration does not lie on the self-motion of its task point");
  const double L = m.length();
  auto arc = [&](double psi) {
    const double a = std::fmod(psi - m.lower_bound(), L);
    return a < 0.0 ? a + L : a;
  };
  const double psi_q = arc(pq.psi), psi_b = arc(m.project(model.connection_configuration(sheet, 1, x)).psi);
  if (std::min({psi_q, L - psi_q, std::abs(psi_q - psi_b)}) < kOn * L)
    throw InvalidInput(key + ": the fixed configuration lies on a singularity connection path, where its homotopy class "
                             "is ambiguous; move it off");
  return psi_q < psi_b ? 0 : 1;
}

}  // namespace

void RoadmapOptions::validate() const {
  if (!(label_offset > 0.0 && label_offset < 0.5)) throw InvalidInput("roadmap.label_offset: expected a number in (0, 0.5)");
  if (closed_on_condition >= 0 && (fixed_start || fixed_end))
    throw InvalidInput("deform.boundary: periodic ends cannot be fixed too");
  if (search.seeds < 1) throw InvalidInput("bb.roadmap_seeds: expected a positive number of seeds");
}

int nearest_node(const Roadmap& roadmap, int layer, const JointVector& q, double* distance) {
  return nearest_path(roadmap.node_paths[static_cast<size_t>(layer)], q, distance);
}

Roadmap build_roadmap(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                      const BifurcationModel& model, const RoadmapOptions& options, const TerminationCondition& stop) {
  options.validate();
  Roadmap out;
  out.fixed_start = options.fixed_start;
  out.fixed_end = options.fixed_end;
  out.coregular_values = model.coregular_values(task);
  const bool closed = options.closed_on_condition >= 0;
  if (closed) {  // a cycle shifted onto a coregular value: its roots at the ends are the end layers
    constexpr double kEnd = 1e-7;
    std::vector<CoregularValue> cv{{0.0, options.closed_on_condition}};
    for (const auto& c : out.coregular_values)
      if (c.t > kEnd && c.t < 1.0 - kEnd) cv.push_back(c);
    cv.push_back({1.0, options.closed_on_condition});
    out.coregular_values = std::move(cv);
  }
  const auto& cv = out.coregular_values;
  const bool start_on = !cv.empty() && cv.front().t == 0.0, end_on = !cv.empty() && cv.back().t == 1.0;
  if (options.fixed_start && start_on)
    throw InvalidInput("start: a fixed start on a coregular value (the task starts on one) is not supported");
  if (options.fixed_end && end_on)
    throw InvalidInput("end: a fixed end on a coregular value (the task ends on one) is not supported");
  std::vector<double> times{0.0};
  std::vector<int> conditions{start_on ? cv.front().condition : -1};
  for (const auto& c : cv)
    if (c.t > 0.0 && c.t < 1.0) times.push_back(c.t), conditions.push_back(c.condition);
  times.push_back(1.0);
  conditions.push_back(end_on ? cv.back().condition : -1);
  const int K = static_cast<int>(times.size()) - 1;

  selfmotion::TraceOptions trace;
  trace.criterion = options.criterion;
  selfmotion::SelfMotionTracer tracer(chain, task.space(), trace);

  // sub-tasks
  for (int k = 0; k < K; ++k) {
    Subtask s;
    s.t0 = times[static_cast<size_t>(k)];
    s.t1 = times[static_cast<size_t>(k + 1)];
    s.start_condition = conditions[static_cast<size_t>(k)];
    s.end_condition = conditions[static_cast<size_t>(k + 1)];
    s.sheet = model.sheet(task_point(task, 0.5 * (s.t0 + s.t1)));
    const bool a = s.start_condition >= 0, b = s.end_condition >= 0;
    s.kind = a && b ? SubtaskKind::kCoregular : b ? SubtaskKind::kStart : a ? SubtaskKind::kTerminal : SubtaskKind::kWhole;
    s.fixed_start = k == 0 && options.fixed_start.has_value();
    s.fixed_end = k == K - 1 && options.fixed_end.has_value();
    if (s.kind == SubtaskKind::kWhole && s.fixed_start != s.fixed_end)
      throw InvalidInput("deform.boundary: a task without coregular values needs both ends free or both fixed");
    if (s.counts_crossings() && model.connection_paths(s.sheet) == 0)
      throw InvalidInput("roadmap: sub-task " + std::to_string(k + 1) + " (t in [" + std::to_string(s.t0) + ", " +
                         std::to_string(s.t1) + "]) " +
                         (s.kind == SubtaskKind::kCoregular ? "runs between coregular values" : "has a fixed end") +
                         " in W-sheet " + std::to_string(s.sheet + 1) + ", where the " + model.name() +
                         " model has no singularity connection path to count its windings");
    out.subtasks.push_back(s);
  }

  // nodes: bifurcation branches at coregular layers, regular manifolds at free task ends
  for (int layer = 0; layer <= K; ++layer) {
    if (stop.should_stop()) {
      out.complete = false;
      return out;
    }
    const double t = times[static_cast<size_t>(layer)];
    const TaskVector x = task_point(task, t);
    const int condition = conditions[static_cast<size_t>(layer)];
    if (condition >= 0) {
      JointVector q_s;
      if (!tracer.locate_singularity(x, model.singular_configuration(x, condition), q_s))
        throw InvalidInput("roadmap: the singular configuration of the coregular value at t = " + std::to_string(t) +
                           " could not be refined");
      auto branches = selfmotion::trace_branches(tracer, x, q_s);
      if (branches.branches.size() != 2)
        throw InvalidInput("roadmap: the coregular self-motion at t = " + std::to_string(t) + " has " +
                           std::to_string(branches.branches.size()) + " bifurcation branches, the sub-task roadmaps need 2");
      out.node_paths.push_back(std::move(branches.branches));
      out.singular_configurations.push_back(q_s);
    } else if ((layer == 0 && options.fixed_start) || (layer == K && options.fixed_end)) {
      const JointVector& fixed = layer == 0 ? *options.fixed_start : *options.fixed_end;
      auto m = tracer.trace(x, fixed);  // the self-motion through the fixed configuration, for its distance
      if (m.project(fixed).distance > 1e-6)
        throw InvalidInput(std::string(layer == 0 ? "start" : "end") + ": the fixed configuration does not realise the task's " +
                           (layer == 0 ? "start" : "end") + " point (project it first)");
      out.node_paths.push_back({std::move(m)});
      out.singular_configurations.emplace_back();
    } else {
      const int sheet = out.subtasks[static_cast<size_t>(layer == 0 ? 0 : K - 1)].sheet;
      auto manifolds = selfmotion::find_self_motion_paths(tracer, x, options.search, stop);
      if (stop.should_stop()) {  // a search cut short finds too few manifolds: no verdict on them
        out.complete = false;
        return out;
      }
      if (static_cast<int>(manifolds.size()) != model.manifold_count(sheet)) {
        throw InvalidInput("roadmap: found " + std::to_string(manifolds.size()) + " self-motion manifolds at t = " +
                           std::to_string(t) + ", W-sheet " + std::to_string(sheet + 1) + " has " +
                           std::to_string(model.manifold_count(sheet)) + limits_verdict(chain, task.space(), trace, x, options.search));
      }
      out.node_paths.push_back(std::move(manifolds));
      out.singular_configurations.emplace_back();
    }
  }

  // sub-task roadmaps and their label maps
  std::vector<SubtaskPlacement> placements;
  for (int k = 0; k < K; ++k) {
    if (stop.should_stop()) {
      out.complete = false;
      return out;
    }
    const auto& s = out.subtasks[static_cast<size_t>(k)];
    const int w = model.manifold_count(s.sheet);
    auto fixed_label = [&](int end) {
      if (!(end == 0 ? s.fixed_start : s.fixed_end)) return -1;
      const double t = end == 0 ? s.t0 : s.t1;
      return fixed_end_label(tracer, model, s.sheet, w, task_point(task, t), end == 0 ? *options.fixed_start : *options.fixed_end,
                             end == 0 ? "start" : "end");
    };
    SubtaskPlacement p{s.fixed_start || s.fixed_end ? make_fixed_end_roadmap(s.kind, w, fixed_label(0), fixed_label(1))
                                                    : make_subtask_roadmap(s.kind, w),
                       {}, {}};
    p.start_map = identity(p.roadmap.start_nodes);
    p.end_map = identity(p.roadmap.end_nodes);
    const double eps = options.label_offset * (s.t1 - s.t0);
    const auto& start_nodes = out.node_paths[static_cast<size_t>(k)];
    const auto& end_nodes = out.node_paths[static_cast<size_t>(k + 1)];
    if (s.counts_crossings()) {
      for (const int end : {0, 1}) {
        if (end == 0 ? s.fixed_start : s.fixed_end) continue;  // the one node of a fixed end
        const double t = end == 0 ? s.t0 + eps : s.t1 - eps;
        const TaskVector x = task_point(task, t);
        std::vector<int> found;
        for (int path = 0; path < (p.roadmap.manifolds == 2 ? 2 : 1); ++path) {
          const auto m = tracer.trace(x, model.connection_configuration(s.sheet, path, x));
          if (!m.closed())
            throw InvalidInput("roadmap: the self-motion through connection path " + std::string(1, static_cast<char>('A' + path)) +
                               " at t = " + std::to_string(t) + " is not closed (" + to_string(m.upper_stop().reason) + ")");
          found.push_back(nearest_node(out, end == 0 ? k : k + 1, m.configuration(0.25 * m.length())));
        }
        if (found.size() == 2 && found[0] == found[1])
          throw InvalidInput("roadmap: both connection paths of sub-task " + std::to_string(k + 1) +
                             " lie next to the same bifurcation branch at t = " + std::to_string(t));
        auto& map = end == 0 ? p.start_map : p.end_map;
        map = {found[0], 1 - found[0]};
      }
    } else if (p.roadmap.manifolds == 2 || s.kind == SubtaskKind::kWhole) {
      if (s.kind == SubtaskKind::kStart || s.kind == SubtaskKind::kWhole) {
        const double t_to = s.kind == SubtaskKind::kStart ? s.t1 - eps : s.t1;
        for (int m = 0; m < p.roadmap.start_nodes; ++m)
          p.end_map[static_cast<size_t>(m)] = carried_to(chain, task, options.criterion, s.t0,
                                                         start_nodes[static_cast<size_t>(m)].configuration(0.0), t_to, end_nodes);
      } else {  // terminal: carry each end manifold backward
        for (int m = 0; m < p.roadmap.end_nodes; ++m)
          p.start_map[static_cast<size_t>(m)] = carried_to(chain, task, options.criterion, s.t1,
                                                           end_nodes[static_cast<size_t>(m)].configuration(0.0), s.t0 + eps,
                                                           start_nodes);
      }
    }
    placements.push_back(std::move(p));
  }
  out.graph = std::make_unique<BifurcationBranchRoadmap>(std::move(placements), times);
  if (closed) {  // the end layer is the start layer's coregular self-motion again
    std::vector<int> closure;
    for (const auto& branch : out.node_paths.front())
      closure.push_back(nearest_node(out, K, branch.configuration(branch.lower_bound() + 0.5 * branch.length())));
    out.graph->close(std::move(closure));
  }
  return out;
}

SubtaskClass classify_subtask_path(const Roadmap& roadmap, int k, const BifurcationModel& model,
                                   const rikc::TaskManipulationPath& task, selfmotion::SelfMotionTracer& tracer,
                                   const std::vector<instant::PathSample>& samples) {
  const auto& s = roadmap.subtasks[static_cast<size_t>(k)];
  const instant::PathSample* first = nullptr;
  const instant::PathSample* last = nullptr;
  for (const auto& p : samples) {
    if (p.t < s.t0 - 1e-9 || p.t > s.t1 + 1e-9) continue;
    if (!first) first = &p;
    last = &p;
  }
  if (!first || first == last) throw InvalidInput("roadmap: the joint path has no samples in sub-task " + std::to_string(k + 1));
  SubtaskClass c;
  c.from = nearest_node(roadmap, k, first->q, &c.start_distance);
  c.to = nearest_node(roadmap, k + 1, last->q, &c.end_distance);
  if (s.counts_crossings())
    c.crossings = net_crossings(connection_crossings(model, s.sheet, task, tracer, samples, s.t0, s.t1));
  const auto& placement = roadmap.graph->subtasks()[static_cast<size_t>(k)];
  auto local = [](const std::vector<int>& map, int global) {
    for (size_t i = 0; i < map.size(); ++i)
      if (map[i] == global) return static_cast<int>(i);
    return -1;
  };
  const auto* edge = placement.roadmap.find(local(placement.start_map, c.from), local(placement.end_map, c.to), c.crossings);
  c.edge_number = edge ? edge->number : -1;
  return c;
}

}  // namespace bb::roadmap
