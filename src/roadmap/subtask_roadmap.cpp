#include "roadmap/subtask_roadmap.hpp"

#include "rikc/types.hpp"

namespace bb::roadmap {

std::string SubtaskRoadmap::label() const {
  const char* k = kind == SubtaskKind::kStart ? "S" : kind == SubtaskKind::kTerminal ? "T" : kind == SubtaskKind::kCoregular ? "C" : "W";
  return k + std::to_string(manifolds);
}

int SubtaskRoadmap::classes_per_start_node() const {
  std::vector<int> out(static_cast<size_t>(start_nodes), 0);
  for (const auto& e : edges) ++out[static_cast<size_t>(e.from)];
  for (const int n : out)
    if (n != out.front()) throw InvalidInput("roadmap: sub-task " + label() + " is not symmetric in its start nodes");
  return out.front();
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
