#pragma once
// Best-first enumeration of bb-roadmap routes by their lower bound (Step 5 of Sec. 3.3): each edge
// (a sub-task homotopy class) weighs its sub-task optimum cost, a route's lower bound is the sum
// along it. With the exact cost-to-go h(v) (the cheapest completion from v, by dynamic programming
// backward over the layers) an A* search over partial routes pops complete routes in increasing
// lower bound, so the work grows with the routes taken, not with the millions that exist (the
// k-shortest-paths idea for a layered DAG). On a closed roadmap (periodic ends) the routes from each
// start branch go back to its own end branch, with a cost-to-go of their own.
#include <deque>
#include <functional>
#include <queue>
#include <utility>
#include <vector>

#include "roadmap/bifurcation_branch_roadmap.hpp"

namespace bb::global {

using RoadmapEdge = roadmap::RoadmapGraph::edge_descriptor;

class RouteQueue {
 public:
  /// weight(edge) >= 0. Keeps a reference to the roadmap.
  RouteQueue(const roadmap::BifurcationBranchRoadmap& roadmap, std::function<double(const RoadmapEdge&)> weight);

  /// The next route (one edge per sub-task) in increasing lower bound; false when all are taken.
  bool next(std::vector<RoadmapEdge>& route, double& lower_bound);
  /// The smallest lower bound of the routes not yet taken (+inf when none).
  [[nodiscard]] double peek_lower_bound();
  [[nodiscard]] long taken() const { return taken_; }
  /// Gives routes taken back (Step 5's look-ahead), in the order they were taken: they come next,
  /// in that order, before every route not taken.
  void give_back(std::vector<std::pair<std::vector<RoadmapEdge>, double>> routes);

 private:
  struct Partial {
    double f = 0.0, g = 0.0;
    roadmap::RoadmapVertex vertex = 0;
    long node = -1;  ///< index into tree_ of the last edge, -1 at a start vertex
    int group = 0;   ///< which cost-to-go: the start branch on a closed roadmap, else 0
    bool operator<(const Partial& o) const { return f > o.f; }  // min-heap
  };
  struct TreeNode {
    RoadmapEdge edge;
    long parent = -1;
  };
  void settle();  // pops partial routes until the top is complete

  const roadmap::BifurcationBranchRoadmap& roadmap_;
  std::function<double(const RoadmapEdge&)> weight_;
  std::vector<std::vector<double>> to_go_;  ///< [group][vertex]
  std::priority_queue<Partial> heap_;
  std::vector<TreeNode> tree_;
  int last_layer_ = 0;
  long taken_ = 0;
  std::deque<std::pair<std::vector<RoadmapEdge>, double>> given_back_;
};

}  // namespace bb::global
