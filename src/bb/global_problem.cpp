#include "bb/global_problem.hpp"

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

}  // namespace bb::global
