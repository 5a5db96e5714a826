#include "global/route_search.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

namespace bb::global {

RouteQueue::RouteQueue(const roadmap::BifurcationBranchRoadmap& roadmap, std::function<double(const RoadmapEdge&)> weight)
    : roadmap_(roadmap), weight_(std::move(weight)) {
  const auto& g = roadmap_.graph();
  last_layer_ = roadmap_.subtask_count();
  const int groups = roadmap_.closed() ? roadmap_.nodes_in_layer(0) : 1;
  to_go_.assign(static_cast<size_t>(groups),
                std::vector<double>(boost::num_vertices(g), std::numeric_limits<double>::infinity()));
  for (int group = 0; group < groups; ++group) {
    auto& to_go = to_go_[static_cast<size_t>(group)];
    for (int layer = last_layer_; layer >= 0; --layer)
      for (int b = 0; b < roadmap_.nodes_in_layer(layer); ++b) {
        const auto v = roadmap_.vertex(layer, b);
        if (layer == last_layer_) {
          if (!roadmap_.closed() || b == roadmap_.closure(group)) to_go[v] = 0.0;
          continue;
        }
        for (const auto e : boost::make_iterator_range(boost::out_edges(v, g)))
          to_go[v] = std::min(to_go[v], weight_(e) + to_go[boost::target(e, g)]);
      }
  }
  for (int b = 0; b < roadmap_.nodes_in_layer(0); ++b) {
    const auto v = roadmap_.vertex(0, b);
    const int group = roadmap_.closed() ? b : 0;
    const double h = to_go_[static_cast<size_t>(group)][v];
    if (std::isfinite(h)) heap_.push({h, 0.0, v, -1, group});
  }
}

void RouteQueue::settle() {
  const auto& g = roadmap_.graph();
  while (!heap_.empty() && g[heap_.top().vertex].layer != last_layer_) {
    const Partial p = heap_.top();
    heap_.pop();
    for (const auto e : boost::make_iterator_range(boost::out_edges(p.vertex, g))) {
      const auto v = boost::target(e, g);
      const double h = to_go_[static_cast<size_t>(p.group)][v];
      if (!std::isfinite(h)) continue;
      tree_.push_back({e, p.node});
      const double gv = p.g + weight_(e);
      heap_.push({gv + h, gv, v, static_cast<long>(tree_.size()) - 1, p.group});
    }
  }
}

bool RouteQueue::next(std::vector<RoadmapEdge>& route, double& lower_bound) {
  if (!given_back_.empty()) {
    route = std::move(given_back_.front().first);
    lower_bound = given_back_.front().second;
    given_back_.pop_front();
    ++taken_;
    return true;
  }
  settle();
  if (heap_.empty()) return false;
  const Partial p = heap_.top();
  heap_.pop();
  route.clear();
  for (long n = p.node; n >= 0; n = tree_[static_cast<size_t>(n)].parent) route.push_back(tree_[static_cast<size_t>(n)].edge);
  std::reverse(route.begin(), route.end());
  lower_bound = p.g;
  ++taken_;
  return true;
}

double RouteQueue::peek_lower_bound() {
  if (!given_back_.empty()) return given_back_.front().second;
  settle();
  return heap_.empty() ? std::numeric_limits<double>::infinity() : heap_.top().f;
}

void RouteQueue::give_back(std::vector<std::pair<std::vector<RoadmapEdge>, double>> routes) {
  taken_ -= static_cast<long>(routes.size());
  given_back_.insert(given_back_.begin(), std::make_move_iterator(routes.begin()), std::make_move_iterator(routes.end()));
}

}  // namespace bb::global
