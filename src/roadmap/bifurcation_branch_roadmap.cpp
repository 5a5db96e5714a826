#include "roadmap/bifurcation_branch_roadmap.hpp"

#include <algorithm>
#include <boost/graph/graphviz.hpp>
#include <boost/graph/topological_sort.hpp>
#include <ostream>

#include "rikc/types.hpp"

namespace bb::roadmap {
namespace {

std::uint64_t checked_multiply(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r = 0;
  if (__builtin_mul_overflow(a, b, &r)) throw InvalidInput("roadmap: the number of homotopy classes exceeds 2^64");
  return r;
}

std::uint64_t checked_add(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r = 0;
  if (__builtin_add_overflow(a, b, &r)) throw InvalidInput("roadmap: the number of homotopy classes exceeds 2^64");
  return r;
}

void check_permutation(const std::vector<int>& map, int size, const std::string& what) {
  std::vector<int> sorted = map;
  std::sort(sorted.begin(), sorted.end());
  bool ok = static_cast<int>(map.size()) == size;
  for (int i = 0; ok && i < size; ++i) ok = sorted[static_cast<size_t>(i)] == i;
  if (!ok) throw InvalidInput("roadmap: " + what + " is not a permutation of its layer's nodes");
}

// "S", "S_a" at a free start, "q0" at a fixed one, "0a" at a coregular one (periodic ends, where the
// last layer is "0a" again); "T", "T_a", "qf" at the end; "3a" inside.
std::string node_name(int layer, int layers, int branch, int count, const SubtaskRoadmap& first, const SubtaskRoadmap& last) {
  const std::string suffix = count > 1 ? std::string(1, static_cast<char>('a' + branch)) : "";
  if (layer == 0 && first.fixed_start) return "q0";
  if (layer == layers - 1 && last.fixed_end) return "qf";
  if (layer == 0 && first.kind != SubtaskKind::kCoregular) return count > 1 ? "S_" + suffix : "S";
  if (layer == layers - 1 && last.kind != SubtaskKind::kCoregular) return count > 1 ? "T_" + suffix : "T";
  if (layer == layers - 1) return "K" + suffix;  // renamed by close()
  return std::to_string(layer) + suffix;
}

}  // namespace

BifurcationBranchRoadmap::BifurcationBranchRoadmap(std::vector<SubtaskPlacement> subtasks, std::vector<double> layer_times)
    : subtasks_(std::move(subtasks)), times_(std::move(layer_times)) {
  if (subtasks_.empty()) throw InvalidInput("roadmap: a task needs at least one sub-task");
  if (times_.size() != subtasks_.size() + 1) throw InvalidInput("roadmap: one layer time per sub-task end expected");
  const int K = static_cast<int>(subtasks_.size());
  for (int k = 0; k < K; ++k) {
    const auto& s = subtasks_[static_cast<size_t>(k)];
    if (k + 1 < K && s.roadmap.end_nodes != subtasks_[static_cast<size_t>(k + 1)].roadmap.start_nodes)
      throw InvalidInput("roadmap: sub-tasks " + std::to_string(k + 1) + " (" + s.roadmap.label() + ") and " +
                         std::to_string(k + 2) + " disagree on the nodes they share");
    check_permutation(s.start_map, s.roadmap.start_nodes, "the start map of sub-task " + std::to_string(k + 1));
    check_permutation(s.end_map, s.roadmap.end_nodes, "the end map of sub-task " + std::to_string(k + 1));
  }
  layers_.resize(static_cast<size_t>(K + 1));
  for (int layer = 0; layer <= K; ++layer) {
    const int count = layer < K ? subtasks_[static_cast<size_t>(layer)].roadmap.start_nodes
                                : subtasks_.back().roadmap.end_nodes;
    for (int b = 0; b < count; ++b)
      layers_[static_cast<size_t>(layer)].push_back(
          boost::add_vertex(RoadmapNode{layer, b, times_[static_cast<size_t>(layer)], node_name(layer, K + 1, b, count, subtasks_.front().roadmap,
                                                                             subtasks_.back().roadmap)}, graph_));
  }
  for (int k = 0; k < K; ++k) {
    const auto& s = subtasks_[static_cast<size_t>(k)];
    for (const auto& e : s.roadmap.edges)
      boost::add_edge(vertex(k, s.start_map[static_cast<size_t>(e.from)]), vertex(k + 1, s.end_map[static_cast<size_t>(e.to)]),
                      RoadmapEdge{k, e.number, e.crossings}, graph_);
  }
}

void BifurcationBranchRoadmap::close(std::vector<int> end_of_start) {
  const int last = static_cast<int>(layers_.size()) - 1;
  if (nodes_in_layer(0) != nodes_in_layer(last)) throw InvalidInput("roadmap: a closed roadmap needs as many end as start nodes");
  check_permutation(end_of_start, nodes_in_layer(0), "the closure of the roadmap");
  closure_ = std::move(end_of_start);
  for (int b = 0; b < nodes_in_layer(0); ++b)  // the end node is the start node again
    graph_[vertex(last, closure_[static_cast<size_t>(b)])].name = graph_[vertex(0, b)].name;
}

std::uint64_t BifurcationBranchRoadmap::count_classes_by_formula() const {
  bool symmetric = !closed();
  for (size_t k = 1; symmetric && k < subtasks_.size(); ++k) symmetric = subtasks_[k].roadmap.symmetric();
  if (symmetric) {  // (3.4)
    std::uint64_t n = subtasks_.front().roadmap.edges.size();
    for (size_t k = 1; k < subtasks_.size(); ++k)
      n = checked_multiply(n, static_cast<std::uint64_t>(subtasks_[k].roadmap.classes_per_start_node()));
    return n;
  }
  // its matrix form: routes[i][j] from branch i of layer 0 to branch j of layer k
  const size_t n0 = static_cast<size_t>(nodes_in_layer(0));
  std::vector<std::vector<std::uint64_t>> routes(n0);
  for (size_t i = 0; i < n0; ++i) routes[i].assign(n0, 0), routes[i][i] = 1;
  for (const auto& s : subtasks_) {
    std::vector<std::vector<std::uint64_t>> next(n0, std::vector<std::uint64_t>(static_cast<size_t>(s.roadmap.end_nodes), 0));
    for (size_t i = 0; i < n0; ++i)
      for (const auto& e : s.roadmap.edges) {
        auto& cell = next[i][static_cast<size_t>(s.end_map[static_cast<size_t>(e.to)])];
        cell = checked_add(cell, routes[i][static_cast<size_t>(s.start_map[static_cast<size_t>(e.from)])]);
      }
    routes = std::move(next);
  }
  std::uint64_t total = 0;
  for (size_t i = 0; i < n0; ++i)
    for (size_t j = 0; j < routes[i].size(); ++j)
      if (!closed() || static_cast<int>(j) == closure_[i]) total = checked_add(total, routes[i][j]);
  return total;
}

std::uint64_t BifurcationBranchRoadmap::count_classes_by_traversal() const {
  std::vector<RoadmapVertex> order;
  boost::topological_sort(graph_, std::back_inserter(order));  // reverse topological order
  const int last = static_cast<int>(layers_.size()) - 1;
  std::uint64_t total = 0;
  // closed: the routes to each end branch separately; open: to any
  for (int target = 0; target < (closed() ? nodes_in_layer(last) : 1); ++target) {
    std::vector<std::uint64_t> routes(boost::num_vertices(graph_), 0);  // routes from a vertex to the target(s)
    for (const RoadmapVertex v : order) {
      if (graph_[v].layer == last) {
        routes[v] = !closed() || graph_[v].branch == target ? 1 : 0;
        continue;
      }
      for (const auto e : boost::make_iterator_range(boost::out_edges(v, graph_)))
        routes[v] = checked_add(routes[v], routes[boost::target(e, graph_)]);
    }
    for (int b = 0; b < nodes_in_layer(0); ++b)
      if (!closed() || closure_[static_cast<size_t>(b)] == target) total = checked_add(total, routes[vertex(0, b)]);
  }
  return total;
}

void BifurcationBranchRoadmap::write_dot(std::ostream& out) const {
  boost::write_graphviz(
      out, graph_,
      [&](std::ostream& o, RoadmapVertex v) {
        const auto& n = graph_[v];
        o << "[label=\"" << n.name << "\", t=\"" << n.t << "\", shape=circle, style=filled, fillcolor="
          << (n.layer == 0 || n.layer + 1 == static_cast<int>(layers_.size()) ? "white" : "black, fontcolor=white") << "]";
      },
      [&](std::ostream& o, RoadmapGraph::edge_descriptor e) {
        const auto& d = graph_[e];
        o << "[label=\"" << d.number << " (" << d.crossings[0] << "," << d.crossings[1] << ")\", subtask=\""
          << d.subtask + 1 << "\"]";
      },
      [](std::ostream& o) { o << "rankdir=LR;\n"; });
}

}  // namespace bb::roadmap
