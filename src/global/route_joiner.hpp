#pragma once
// Step 4 of the bb-algorithm (Sec. 3.3, Sec. 3.5.3): initial joint paths in one route's classes,
// built from the sub-task optima of Step 3, over the whole task or over a window of consecutive
// sub-tasks (whose ends are then free).
#include <map>
#include <optional>
#include <tuple>
#include <vector>

#include "global/subtask_classes.hpp"

namespace bb::global {

/// Step 4's outcome: a path, a failure, or no such variant to build.
enum class JoinStatus { kJoined, kFailed, kNoSuchVariant };
struct BuiltPath {
  JoinStatus status = JoinStatus::kFailed;
  std::optional<Samples> path;  ///< when kJoined
};

class RouteJoiner {
 public:
  /// classes[k]: Step 3's data of sub-task k. Keeps references; they must outlive the joiner.
  RouteJoiner(GlobalProblem& problem, const std::vector<std::vector<SubtaskClassData>>& classes)
      : p_(problem), classes_(classes) {}

  /// The data of edge e of sub-task k; without seeds or optima when Step 2 did not seed it (every
  /// join through it then fails, and its bound stays 0).
  [[nodiscard]] const SubtaskClassData& data(int k, const RoadmapEdge& e) const;

  /// Every sub-task optimum of the sub-tasks k0, ..., k0 + edges.size() - 1, each trimmed by
  /// `fraction` of the shorter neighbouring sub-task around every coregular time between them and
  /// rejoined there by a short bi-directional path across the bifurcation branch they share: a
  /// smooth path next to the class optimum, so its deformation converges in few iterations.
  /// nullopt when a join misses or leaves the classes.
  [[nodiscard]] std::optional<Samples> join_range(const std::vector<RoadmapEdge>& edges, int k0, double fraction);
  [[nodiscard]] std::optional<Samples> join_all(const std::vector<RoadmapEdge>& route, double fraction) {
    return join_range(route, 0, fraction);
  }

  /// A chain of sweeps over the same sub-tasks: sub-task k0's optimum, then each coregular
  /// sub-task swept in its class from where the path is to the end of that sub-task's optimum, a
  /// sub-task that ends at the task end by a free instantaneous path. to_seed_ends: the same with
  /// the first Step 2 seed of each class in place of its optimum (other ends on the node paths).
  /// nullopt when a piece misses or leaves its class.
  [[nodiscard]] std::optional<Samples> sweep_range(const std::vector<RoadmapEdge>& edges, int k0, bool to_seed_ends = false);
  [[nodiscard]] std::optional<Samples> sweep_chain(const std::vector<RoadmapEdge>& route) { return sweep_range(route, 0); }

  /// The least-travel chain over the same sub-tasks (session 18): a junction configuration at each
  /// coregular time inside the range, and at each end a configuration or a free path, chosen among
  /// `samples` configurations of each node path by dynamic programming to make the sum over the
  /// sub-tasks of their estimated costs least: a sweep's self-motion part, (arc)^2 / (2 duration),
  /// with the arc sweep_arcs measures (no connection is planned for the choice); a free end
  /// piece's (3.2). Then each sub-task is swept in its class between its chosen ends (a free end by
  /// a free instantaneous path); a sweep that fails is barred and the choice made again (up to 16
  /// times). Where the sub-task optima's ends lie far apart on a branch, every chain through them
  /// carries a whole joint turn that the deformation keeps; this one puts the junctions where little
  /// self-motion is needed. The classes are the roadmap's (a class Step 2 never seeded too); the
  /// arcs of a class are computed once (its node samples are the same for every range).
  /// nullopt when no choice has a finite cost or every chain tried misses or leaves its classes.
  [[nodiscard]] std::optional<Samples> least_travel_range(const std::vector<RoadmapEdge>& edges, int k0, int samples = 12);

  /// Step 4 as the thesis states it: the optima of sub-tasks k = parity, parity + 2, ... joined
  /// within the route's classes; `variant` > 0 takes the second-best optimum of the variant-th
  /// used sub-task that has one (kNoSuchVariant when there is none).
  [[nodiscard]] BuiltPath build(const std::vector<RoadmapEdge>& route, int parity, int variant);

  /// Periodic ends (Sec. 3.5.3: "connect the terminal point of q_C to the starting point of q_A"):
  /// the path made cyclic, q(1) = q(0) up to whole turns, by a bi-directional join over the last
  /// `fraction` of the last sub-task to the start configuration lifted near it, or else over the
  /// first `fraction` of the first sub-task from the end configuration, or else by the last sub-task
  /// swept again in its class to the start configuration (close_by_sweep). nullopt when none meets
  /// within the route's classes.
  [[nodiscard]] std::optional<Samples> close(const Samples& path, const std::vector<RoadmapEdge>& route, double fraction);

  /// The Step 2 seeds of the classes chained as they are: Step 2 seeds every class from the same
  /// samples of each node path, so seeds of consecutive classes meet exactly (up to whole turns)
  /// where one's end sample is the other's start; cyclic: the last seed also ends where the first
  /// starts (a periodic route over the whole task, k0 = 0). Checked: every piece in its class (and a
  /// cycle in its route). nullopt when no choice of seeds meets throughout.
  [[nodiscard]] std::optional<Samples> seed_chain(const std::vector<RoadmapEdge>& edges, int k0, bool cyclic) const;

 private:
  /// close()'s third way: the last sub-task swept again to the start configuration
  [[nodiscard]] std::optional<Samples> close_by_sweep(const Samples& path, const std::vector<RoadmapEdge>& route);
  /// q(t) projected onto x(t), or nullopt when the projection fails
  [[nodiscard]] std::optional<JointVector> on_task(const Samples& path, double t) const;
  /// least_travel_range's per-class table: the candidate configurations at each end (the node's
  /// samples; a fixed end's configuration) and the sweep arcs between them; the free paths from
  /// each candidate at one end that stay in the class, once a range ends in the class
  struct FreePiece {
    Samples path;
    double cost = 0.0;  ///< (3.2) over the sub-task
  };
  struct TravelTable {
    std::vector<JointVector> from, to;
    std::vector<std::vector<double>> arcs;  ///< [from][to], infinity: no sweep
    std::optional<std::vector<std::optional<FreePiece>>> free_from_end;    ///< [to]: back from `to` over the sub-task
    std::optional<std::vector<std::optional<FreePiece>>> free_from_start;  ///< [from]: on from `from`
  };
  TravelTable& travel_table(int k, const RoadmapEdge& e, int samples);
  const std::vector<std::optional<FreePiece>>& free_pieces(int k, const RoadmapEdge& e, TravelTable& t, int end);
  GlobalProblem& p_;
  const std::vector<std::vector<SubtaskClassData>>& classes_;
  std::map<std::tuple<int, RoadmapEdge, int>, TravelTable> travel_;
};

}  // namespace bb::global
