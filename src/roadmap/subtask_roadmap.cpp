#include "roadmap/subtask_roadmap.hpp"

#include <algorithm>

#include "rikc/types.hpp"

namespace bb::roadmap {

std::string SubtaskRoadmap::label() const {
  const char* k = kind == SubtaskKind::kStart ? "S" : kind == SubtaskKind::kTerminal ? "T" : kind == SubtaskKind::kCoregular ? "C" : "W";
  const std::string fixed = fixed_start && fixed_end ? "(q0,qf)" : fixed_start ? "(q0)" : fixed_end ? "(qf)" : "";
  return k + std::to_string(manifolds) + fixed;
}

std::vector<int> SubtaskRoadmap::classes_per_node() const {
  std::vector<int> out(static_cast<size_t>(start_nodes), 0);
  for (const auto& e : edges) ++out[static_cast<size_t>(e.from)];
  return out;
}

bool SubtaskRoadmap::symmetric() const {
  const auto n = classes_per_node();
  return std::all_of(n.begin(), n.end(), [&](int v) { return v == n.front(); });
}

int SubtaskRoadmap::classes_per_start_node() const {
  if (!symmetric()) throw InvalidInput("roadmap: sub-task " + label() + " is not symmetric in its start nodes");
  return classes_per_node().front();
}

const SubtaskEdge* SubtaskRoadmap::find(int from, int to, const std::array<int, 2>& crossings) const {
  for (const auto& e : edges)
    if (e.from == from && e.to == to && e.crossings == crossings) return &e;
  return nullptr;
}

SubtaskRoadmap make_subtask_roadmap(SubtaskKind kind, int w) {
  if (w != 1 && w != 2)
    throw InvalidInput("roadmap: sub-task roadmaps exist for W-sheets with 1 or 2 closed self-motion manifolds, got " +
                       std::to_string(w));
  SubtaskRoadmap r;
  r.kind = kind;
  r.manifolds = w;
  auto add = [&](int from, int to, int ha = 0, int hb = 0) {
    r.edges.push_back({from, to, {ha, hb}, static_cast<int>(r.edges.size()) + 1});
  };
  switch (kind) {
    case SubtaskKind::kStart:  // Fig. 3.8a-b: the regular manifold(s) to the branches
      r.start_nodes = w;
      r.end_nodes = 2;
      if (w == 1) {
        add(0, 0);
        add(0, 1);
      } else {
        add(0, 0);
        add(1, 1);
      }
      break;
    case SubtaskKind::kTerminal:  // Fig. 3.8c-d
      r.start_nodes = 2;
      r.end_nodes = w;
      if (w == 1) {
        add(0, 0);
        add(1, 0);
      } else {
        add(0, 0);
        add(1, 1);
      }
      break;
    case SubtaskKind::kWhole:
      r.start_nodes = r.end_nodes = w;
      for (int m = 0; m < w; ++m) add(m, m);
      break;
    case SubtaskKind::kCoregular:
      r.start_nodes = r.end_nodes = 2;
      if (w == 2) {  // Table 3.1: one cylinder per branch, wrapping either way
        add(0, 0);
        add(0, 0, 1, 0);
        add(0, 0, -1, 0);
        add(1, 1);
        add(1, 1, 0, 1);
        add(1, 1, 0, -1);
      } else {  // Table 3.2
        add(0, 0);
        add(0, 0, 1, 1);
        add(0, 0, -1, -1);
        add(0, 1, 0, 1);
        add(0, 1, -1, 0);
        add(1, 1);
        add(1, 1, 1, 1);
        add(1, 1, -1, -1);
        add(1, 0, 1, 0);
        add(1, 0, 0, -1);
      }
      break;
  }
  return r;
}

}  // namespace bb::roadmap

namespace bb::roadmap {

SubtaskRoadmap make_fixed_end_roadmap(SubtaskKind kind, int w, int start_label, int end_label) {
  if (kind == SubtaskKind::kCoregular || (start_label < 0 && end_label < 0))
    throw InvalidInput("roadmap: a fixed-end sub-task roadmap needs a fixed task end");
  const SubtaskRoadmap c = make_subtask_roadmap(SubtaskKind::kCoregular, w);
  SubtaskRoadmap r;
  r.kind = kind;
  r.manifolds = w;
  r.fixed_start = start_label >= 0;
  r.fixed_end = end_label >= 0;
  r.start_nodes = r.fixed_start ? 1 : c.start_nodes;
  r.end_nodes = r.fixed_end ? 1 : c.end_nodes;
  for (auto e : c.edges) {
    if ((r.fixed_start && e.from != start_label) || (r.fixed_end && e.to != end_label)) continue;
    if (r.fixed_start) e.from = 0;
    if (r.fixed_end) e.to = 0;
    r.edges.push_back(e);
  }
  if (r.edges.empty())
    throw InvalidInput("roadmap: the fixed start and end configurations lie on different self-motion manifolds of a "
                       "task without coregular values: no joint path joins them");
  return r;
}

}  // namespace bb::roadmap
