#include "global/global_problem.hpp"

#include "instant/start_projection.hpp"

namespace bb::global {
namespace {
selfmotion::TraceOptions trace_options(rikc::Criterion criterion) {
  selfmotion::TraceOptions o;
  o.criterion = criterion;
  return o;
}
}  // namespace

GlobalProblem::GlobalProblem(const rikc::PlanarChain& c, const rikc::TaskManipulationPath& t,
                             const roadmap::BifurcationModel& m, const roadmap::Roadmap& r, rikc::Criterion cr)
    : chain(c), task(t), model(m), roadmap(r), criterion(cr), tracer(c, t.space(), trace_options(cr)) {}

const selfmotion::SelfMotionPath& GlobalProblem::connection_self_motion(int sheet, int landmark, double t) {
  const auto key = std::make_tuple(sheet, landmark, t);
  if (const auto it = connection_paths_.find(key); it != connection_paths_.end()) return it->second;
  TaskVector x;
  task.evaluate(t, x);
  return connection_paths_.emplace(key, tracer.trace(x, model.connection_configuration(sheet, landmark, x))).first->second;
}

const Samples* GlobalProblem::kept_sweep(const SweepKey& key) const {
  const auto it = sweeps_.find(key);
  return it == sweeps_.end() ? nullptr : &it->second;
}

void GlobalProblem::keep_sweep(SweepKey key, const Samples& path) {
  if (!keep_sweeps || sweep_samples_ + path.size() > kKeptSweepSamples) return;
  if (sweeps_.emplace(std::move(key), path).second) sweep_samples_ += path.size();
}

deform::PathBoundary GlobalProblem::boundary_of(int k0, int k1) const {
  const bool a = fixed_end(k0, 0) != nullptr, b = fixed_end(k1, 1) != nullptr;
  return a && b ? deform::PathBoundary::kFixed
         : a    ? deform::PathBoundary::kFixedStart
         : b    ? deform::PathBoundary::kFixedEnd
                : deform::PathBoundary::kFree;
}

const JointVector* GlobalProblem::fixed_end(int k, int end) const {
  if (end == 0 && subtask(k).fixed_start) return &*roadmap.fixed_start;
  if (end == 1 && subtask(k).fixed_end) return &*roadmap.fixed_end;
  return nullptr;
}

roadmap::SubtaskClass GlobalProblem::classify(int k, const Samples& samples) {
  return roadmap::classify_subtask_path(roadmap, k, model, task, tracer, samples);
}

std::optional<RoadmapEdge> GlobalProblem::edge_of(int k, const roadmap::SubtaskClass& c) const {
  const auto& g = roadmap.graph->graph();
  const auto from = roadmap.graph->vertex(k, c.from), to = roadmap.graph->vertex(k + 1, c.to);
  for (const auto e : boost::make_iterator_range(boost::out_edges(from, g)))
    if (boost::target(e, g) == to && g[e].crossings == c.crossings) return e;
  return std::nullopt;
}

std::optional<std::vector<RoadmapEdge>> GlobalProblem::route_of(const Samples& path) {
  std::vector<RoadmapEdge> route;
  for (int k = 0; k < subtasks(); ++k) {
    const auto e = edge_of(k, classify(k, path));
    if (!e) return std::nullopt;
    route.push_back(*e);
  }
  return route;
}

std::string GlobalProblem::route_text(const std::vector<RoadmapEdge>& route) const {
  const auto& g = roadmap.graph->graph();
  if (route.empty()) return "";
  std::string s = g[boost::source(route.front(), g)].name;
  for (const auto& e : route) {
    s += " " + g[boost::target(e, g)].name;
    const auto& h = g[e].crossings;
    if (h[0] != 0 || h[1] != 0) s += "[" + std::to_string(h[0]) + "," + std::to_string(h[1]) + "]";
  }
  return s;
}

std::optional<Samples> GlobalProblem::piece_on_task(const Samples& path, double t0, double t1) const {
  Samples piece = piece_of(path, t0, t1);
  if (piece.size() < 2) return std::nullopt;
  instant::ProjectionOptions po;
  po.subject = "an end of a witness's piece";
  for (instant::PathSample* s : {&piece.front(), &piece.back()}) {
    TaskVector x;
    task.evaluate(s->t, x);
    const auto p = instant::project_onto_task_point(chain, task.space(), x, s->q, po, "t = " + std::to_string(s->t));
    if (!p.ok()) return std::nullopt;
    s->q = p.q;
  }
  return piece;
}

}  // namespace bb::global
