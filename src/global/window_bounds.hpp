#pragma once
// Lower bounds of complete classes from windows of consecutive sub-tasks (our addition to Step 3
// of Sec. 3.3). The thesis bounds a route by the sum of its sub-task optima, each with free ends;
// a free-end sub-task optimum can hug the pinch of a bifurcation branch at either end, where a
// class that wraps once around a self-motion manifold costs little (the C2 classes with h = +-1),
// while a complete path cannot pinch at every coregular time. The optimum over a window of w
// sub-tasks [t_k, t_{k+w}] in the classes (e_k, ..., e_{k+w-1}), with free ends, is continuous at
// the w - 1 coregular times inside it; since the cost (3.2) is an integral of a non-negative rate,
// the window optima of any partition of the sub-tasks into windows sum to a lower bound of the
// route's class. A route's bound is the largest over the w partitions (offsets 0, ..., w - 1; the
// pieces at the ends may be shorter), and never below the thesis bound. Like the sub-task bounds,
// a window bound is a local optimum standing for the class minimum (the smallest of the
// deformations from five initial paths: joined, swept, swept to the Step 2 seeds' ends, the seeds
// chained, the least-travel chain, since the window's classes admit paths a whole joint turn apart
// that a deformation does not undo; Step 5's bound repair lowers it to any path of its classes found below it; a
// deformation that slips out of its classes is
// deformed again on denser nodes; one that ends on the boundary of its classes, a node on a
// singular configuration, is a local minimum of their closure and bounds them too). A window without a converged
// optimum in its classes falls back to its best split into two shorter windows. Window optima are
// computed when a route first needs them and kept. A window at a fixed task end keeps that end
// fixed (a relaxation otherwise); periodic ends leave the windows inside [0, 1] free.
#include <functional>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "global/route_joiner.hpp"

namespace bb::global {

class WindowBounds {
 public:
  /// window >= 2 sub-tasks; complete: the options of the complete deformations (node times over
  /// the task, the coregular times among them; a window uses those inside it); single: the Step 3
  /// bound of one edge; fraction: of the joins; margin: the relative discretisation error of a
  /// deformed cost, taken off every window optimum (window and complete path refine their nodes
  /// apart; on Task 2, where one window is the whole task, their optima differ by 2e-5 relative).
  /// dense: the same on more nodes, for a window deformation that slipped out of its classes
  /// (nullptr: none). threads: the deformations of a window's initial paths run on up to this many
  /// threads, each as soon as it is built (the building on the calling thread), so that building the
  /// later ones overlaps deforming the first (the bounds are the same at any count; but a
  /// termination condition counting polls, TerminationCondition::after_polls, is polled in the
  /// threads' interleaved order). Ipopt runs one solve at a time in the process (MUMPS is not
  /// thread-safe), so the threads overlap its solves with the rest of the deformations only.
  WindowBounds(GlobalProblem& problem, RouteJoiner& joiner, int window, const deform::DeformOptions& complete,
               std::function<double(const RoadmapEdge&)> single, double fraction, double margin,
               const deform::DeformOptions* dense = nullptr, int threads = 1);

  /// The route's bound; stops early (with a value >= cutoff) once a partition reaches cutoff.
  /// First by the committed windows alone (a partition they take to the cutoff culls the route
  /// without a deformation), then partitions computed, the one the committed windows bound highest
  /// first. commit false: a look-ahead (Step 5 at two or more threads bounds routes ahead of its
  /// commits, with the best cost known then, at or above the one they are committed with): the
  /// windows it computes are kept but counted, and seen by computed_bound, computed_optimum, repair
  /// and the committed-windows pass, only once a committed call uses them, so a committed call
  /// decides as it would without look-ahead and the counts are those of the solve without it. It
  /// mostly finds the windows it needs computed ahead; where the committed windows have changed
  /// since and order its partitions otherwise, it computes the others itself.
  double route_bound(const std::vector<RoadmapEdge>& route, double cutoff, bool commit = true);
  /// Drops the windows computed ahead and never committed (at the end of a round of Step 5: the
  /// bound repair may change the sub-task optima their initial paths were built from).
  void forget_uncommitted();

  [[nodiscard]] long computed() const { return committed_; }
  [[nodiscard]] int window() const { return window_; }

  /// Step 5's bound repair. The optimum of the window of `len` sub-tasks of the route from sub-task
  /// k0 when it was computed and converged (else nullopt: its bound is its singles' or its splits').
  [[nodiscard]] std::optional<double> computed_optimum(const std::vector<RoadmapEdge>& route, int k0, int len) const;
  /// Its bound as route_bound counts it (nullopt: not computed).
  [[nodiscard]] std::optional<double> computed_bound(const std::vector<RoadmapEdge>& route, int k0, int len);
  /// The window's optimum deformed again from `seed` (a path of the route: a witness), nullopt when
  /// that deformation does not converge in the window's classes; then lowered to `cost` (and to the
  /// deformation's) when that is lower. False when nothing was lowered (or the window has no
  /// converged optimum).
  bool repair(const std::vector<RoadmapEdge>& route, int k0, int len, double cost, const Samples* seed, bool* deepened);
  /// The options a window deformation of `len` sub-tasks from k0 runs with (times in the window's [0, 1]).
  [[nodiscard]] deform::DeformOptions window_deform_options(int k0, int len) const { return window_options(k0, len, base_); }
  [[nodiscard]] long failed() const { return failed_; }  ///< windows left at the sum of their single bounds
  /// windows whose optimum only the least-travel chain found (or found lower, by more than 1e-6 relative)
  [[nodiscard]] long lowered_by_least_travel() const { return lowered_by_least_travel_; }
  [[nodiscard]] double seconds() const { return seconds_; }
  /// Called as a window deformation starts: its first and last sub-task and its node count (progress).
  std::function<void(int k0, int k1, int nodes)> on_window;

 private:
  [[nodiscard]] double singles(const std::vector<RoadmapEdge>& edges) const;  ///< the thesis bound of the edges
  /// The bound of one partition of the route: pieces [0, offset), then windows of window_ sub-tasks,
  /// the last one shorter; a running sum from the thesis bound, each piece replacing its singles by
  /// its window bound, until it reaches cutoff. known: the committed windows with an optimum only
  /// (the others stay at their singles, which bound them from below), so nothing is deformed.
  double partition_bound(const std::vector<RoadmapEdge>& route, int offset, double cutoff, bool commit, bool known);
  double piece(int k0, const std::vector<RoadmapEdge>& edges, bool commit);  ///< the bound of one window (one edge: its single)
  std::optional<double> deform_window(int k0, const std::vector<RoadmapEdge>& edges, const Samples& seed);
  [[nodiscard]] deform::DeformOptions window_options(int k0, int n, const deform::DeformOptions& base) const;
  std::optional<double> judge(int k0, const std::vector<RoadmapEdge>& edges, const Samples& seed, const deform::DeformOutcome& first);

  GlobalProblem& p_;
  RouteJoiner& joiner_;
  int window_;
  deform::DeformOptions base_, dense_;
  std::function<double(const RoadmapEdge&)> single_;
  double fraction_;
  double margin_;
  /// A window computed: its optimum, nullopt where none converged (the best split stands); the
  /// bound is taken from it and the singles at each use, so that a repaired single counts at once
  struct Window {
    std::optional<double> optimum;
    bool committed = false;          ///< used by a committed route_bound (counted, seen by the repair)
    bool lowered_by_least_travel = false;
  };
  std::map<std::pair<int, std::vector<RoadmapEdge>>, Window> memo_;
  void commit(Window& w);  ///< counts a window the first time a committed call uses it
  [[nodiscard]] const Window* committed_window(const std::vector<RoadmapEdge>& route, int k0, int len) const;
  double bound_of(int k0, const std::vector<RoadmapEdge>& edges, const std::optional<double>& optimum, bool commit);
  long committed_ = 0;
  long failed_ = 0;
  long lowered_by_least_travel_ = 0;
  double seconds_ = 0.0;
  int depth_ = 0;
  int threads_ = 1;
};

}  // namespace bb::global
