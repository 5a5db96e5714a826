#include "global/rikc_route_solver.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <thread>

#include "arms/planar_3r_vsa/rikc_coregular_values.hpp"
#include "arms/planar_3r_vsa/rikc_joint_limit_bifurcations.hpp"
#include "core/angles.hpp"
#include "core/error.hpp"
#include "global/joint_path.hpp"
#include "global/rikc_step_cost.hpp"
#include "rikc/actuator_map.hpp"

namespace bb::global {
namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::array<int, 3> turns_of(const std::vector<instant::PathSample>& path) {
  std::array<int, 3> turns{0, 0, 0};
  if (path.size() < 2) return turns;
  for (int i = 0; i < 3; ++i)
    turns[static_cast<size_t>(i)] = static_cast<int>(std::lround((path.back().q[i] - path.front().q[i]) / (2.0 * std::numbers::pi)));
  return turns;
}

}  // namespace

void RikcSolveOptions::validate() const {
  deform.validate();
  for (int end = 0; end < 2; ++end)
    if (rikc::holds_end(deform.boundary, end) && !(end == 0 ? ends.start : ends.end))
      throw InvalidInput(std::string(end == 0 ? "start" : "end") + ": required by deform.boundary " + rikc::to_string(deform.boundary) +
                         " (the fixed " + (end == 0 ? "start" : "end") + " configuration)");
  if (max_routes < 1) throw InvalidInput("max_routes: expected at least 1");
  if (!(min_event_gap > 0.0 && min_event_gap < 0.1))
    throw InvalidInput("min_event_gap: expected a time in (0, 0.1), got " + std::to_string(min_event_gap));
  if (!(same_optimum > 0.0 && same_optimum < 1.0))
    throw InvalidInput("same_optimum: expected a relative tolerance in (0, 1), got " + std::to_string(same_optimum));
  if (threads < 0) throw InvalidInput("threads: expected 0 (every core) or more threads, got " + std::to_string(threads));
  if (bound_window < 1 || bound_window > 100) throw InvalidInput("bb.route_bound_window: expected 1 to 100 sub-tasks, got " + std::to_string(bound_window));
  if (!(window_bound_margin >= 0.0 && window_bound_margin < 0.1))
    throw InvalidInput("window_bound_margin: expected a relative margin in [0, 0.1), got " + std::to_string(window_bound_margin));
  dp.validate();
}

std::vector<double> rikc_node_times(const std::vector<double>& events, int nodes, double min_gap) {
  if (nodes < 2) throw InvalidInput("deform.nodes: expected at least 2, got " + std::to_string(nodes));
  std::vector<double> ends{0.0};
  for (const double e : events)
    if (e > 0.0 && e < 1.0) ends.push_back(e);
  ends.push_back(1.0);
  std::vector<double> out{0.0};
  for (size_t k = 0; k + 1 < ends.size(); ++k) {
    const double a = ends[k], b = ends[k + 1], gap = b - a;
    if (gap <= min_gap) continue;
    const int n = std::max(1, static_cast<int>(std::lround(gap * (nodes - 1))));
    for (int j = 0; j < n; ++j) out.push_back(a + gap * (j + 0.5) / n);
  }
  out.push_back(1.0);
  return out;
}

RikcSolveResult rikc_solve(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task, const RikcSolveOptions& options,
                           const RunControl& control) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const auto& space = task.space();
  if (space.kind != rikc::TaskKind::kParticlePlanar || !space.compliance)
    throw InvalidInput("solve: the 3R-VSA route solve needs a particle_planar task with compliance, got a " + space.name() + " task");
  const bool periodic = options.deform.boundary == deform::PathBoundary::kPeriodic;
  if (periodic) {
    TaskVector x0, x1;
    task.evaluate(0.0, x0);
    task.evaluate(1.0, x1);
    if ((x1 - x0).norm() > 1e-9)
      throw InvalidInput("deform.boundary: periodic ends need a task that returns to its start, but x(1) is " +
                         std::to_string((x1 - x0).norm()) + " from x(0)");
  }
  const auto report = [&](const std::string& stage, const std::string& detail, double done, double total) {
    control.report({"solve", stage, detail, done, total, since(t0)});
  };
  RikcSolveResult out;
  // Step 1: the roadmap (Secs. 4.3-4.5)
  report("step 1", "coregular values, joint-limit bifurcations, roadmap", 0, 1);
  const arms::RikcSelfMotionManifolds manifolds(chain);
  const auto coregular = arms::rikc_coregular_values(manifolds, task);
  feasible::BoundaryEdgeOptions edge_options = options.boundary_edges;
  const auto limits = arms::rikc_joint_limit_bifurcations(manifolds, task, coregular, edge_options);
  const arms::RikcRoadmap roadmap = arms::rikc_roadmap(manifolds, task, coregular, limits, options.roadmap);
  out.coregular_values = static_cast<int>(coregular.size());
  out.roadmap_nodes = static_cast<int>(roadmap.nodes.size());
  out.roadmap_edges = static_cast<int>(roadmap.edges.size());
  out.roadmap_inconsistencies = roadmap.inconsistencies;
  out.event_times = arms::rikc_event_times(roadmap);
  for (size_t k = 0; k + 1 < out.event_times.size(); ++k)
    if (out.event_times[k + 1] - out.event_times[k] <= options.min_event_gap) ++out.unpinned_event_gaps;
  out.roadmap_seconds = since(t0);
  // Step 2: the routes
  const arms::RikcRoutes listed = arms::rikc_routes(roadmap, periodic, options.max_routes);
  if (!listed.complete)
    throw InvalidInput("max_routes: the roadmap has more than " + std::to_string(options.max_routes) + " routes");
  // fixed ends: the routes whose feasible self-motion path at that end holds its configuration
  std::vector<arms::RikcRoute> routes;
  std::array<std::optional<JointVector>, 2> fixed;
  for (int end = 0; end < 2; ++end)
    if (rikc::holds_end(options.deform.boundary, end)) fixed[static_cast<size_t>(end)] = end == 0 ? options.ends.start : options.ends.end;
  std::array<std::pair<int, int>, 2> fixed_path{{{0, -1}, {0, -1}}};  // (manifold, feasible path) of each fixed end
  const auto path_at = [&](double t, int manifold, double psi) {  // the feasible path of (manifold, psi) at t, or -1
    TaskVector x;
    task.evaluate(t, x);
    const Vector2 p(x[0], x[1]);
    const auto m = manifolds.manifold(p, manifold);
    const double o = wrap_to_period(psi - m.psi_lower, kTwoPi);
    const auto paths = manifolds.feasible_paths(x, 4096);
    for (size_t k = 0; k < paths.size(); ++k) {
      if (paths[k].manifold != manifold) continue;
      const double lo = wrap_to_period(paths[k].lower.psi - m.psi_lower, kTwoPi), hi = wrap_to_period(paths[k].upper.psi - m.psi_lower, kTwoPi);
      if (o >= std::min(lo, hi) - 1e-9 && o <= std::max(lo, hi) + 1e-9) return static_cast<int>(k);
    }
    return -1;
  };
  for (int end = 0; end < 2; ++end) {
    const auto& q = fixed[static_cast<size_t>(end)];
    if (!q) continue;
    const double t = end;
    TaskVector x;
    task.evaluate(t, x);
    const Vector2 p(x[0], x[1]);
    const double psi = (*q)[0] + (*q)[1] + (*q)[2];
    // its elbow pose: the one whose kinematic configuration at psi is q_p (up to whole turns)
    const auto elbow = manifolds.elbow_of(p, Eigen::Vector3d((*q)[0], (*q)[1], (*q)[2]));
    const int manifold = elbow ? manifolds.manifold_id(p, *elbow, psi) : 0;
    const int path = manifold > 0 ? path_at(t, manifold, psi) : -1;
    if (path < 0)
      throw InvalidInput(std::string(end == 0 ? "start" : "end") + ": the fixed configuration at t = " + std::to_string(end) +
                         " lies on no feasible self-motion path of the task (outside the limits or on a twist alignment)");
    fixed_path[static_cast<size_t>(end)] = {manifold, path};
  }
  for (const auto& route : listed.routes) {
    bool keep = true;
    for (int end = 0; end < 2 && keep; ++end) {
      if (!fixed[static_cast<size_t>(end)]) continue;
      const arms::RikcNodeSide at = arms::rikc_route_point(roadmap, route, static_cast<double>(end));
      keep = at.manifold == fixed_path[static_cast<size_t>(end)].first &&
             path_at(static_cast<double>(end), at.manifold, at.psi) == fixed_path[static_cast<size_t>(end)].second;
    }
    if (keep) routes.push_back(route);
  }
  const size_t n = routes.size();
  report("step 1", std::to_string(n) + (periodic ? " cyclic" : "") + " routes", 1, 1);
  const int hw = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int threads = options.threads > 0 ? options.threads : hw;
  std::mutex mutex;
  // in parallel, one index at a time in increasing order; the first exception is rethrown
  const auto parallel = [&](size_t count, const std::function<void(size_t)>& body) {
    std::atomic<size_t> next{0};
    std::exception_ptr failure;
    const auto work = [&] {
      try {
        for (size_t i; (i = next++) < count;) {
          if (control.stop.should_stop()) return;
          body(i);
        }
      } catch (...) {  // exception boundary
        const std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
      }
    };
    {
      std::vector<std::jthread> pool;
      for (int i = 1; i < std::min<int>(threads, static_cast<int>(std::max<size_t>(count, 1))); ++i) pool.emplace_back(work);
      work();
    }
    if (failure) std::rethrow_exception(failure);
  };

  // The free-end optimum of a route's piece (3.2) over [times.front(), times.back()], deformed from
  // a seed of the route (its followed midlines or its DP seed) with a node at each of `times` the
  // seed holds: the bound of the route's classes there. The piece shrinks to the seed's
  // first and last feasible points inside it; shorter than min_length: none.
  struct PieceOptimum {
    bool converged = false;
    double cost = 0.0;
    double from = 0.0, to = 0.0;  // the piece deformed (inside the times asked for)
    std::vector<double> times;    // the times asked for (the nodes; a repair deforms again on them)
    double min_length = 0.0;
    std::string message;
  };
  const auto piece_optimum = [&](const Samples& seed, const std::vector<double>& times, double min_length) {
    PieceOptimum out_piece;
    out_piece.times = times;
    out_piece.min_length = min_length;
    double a = times.front(), b = times.back();
    const auto exact = [&](double t) {
      return std::any_of(seed.begin(), seed.end(), [&](const auto& s) { return std::abs(s.t - t) < 1e-12; });
    };
    if (!exact(a)) {  // else the piece starts at the seed's first point after a (the seed's points are feasible)
      const auto it = std::find_if(seed.begin(), seed.end(), [&](const auto& s) { return s.t > a; });
      if (it != seed.end()) a = it->t;
    }
    if (!exact(b)) {
      const auto it = std::find_if(seed.rbegin(), seed.rend(), [&](const auto& s) { return s.t < b; });
      if (it != seed.rend()) b = it->t;
    }
    if (!(b - a > min_length)) {
      out_piece.message = "the route's seed too sparse on the piece";
      return out_piece;
    }
    out_piece.from = a;
    out_piece.to = b;
    Samples piece;
    for (const auto& s : seed)
      if (s.t >= a - 1e-12 && s.t <= b + 1e-12) piece.push_back(s);
    deform::DeformOptions d = options.deform;
    d.boundary = deform::PathBoundary::kFree;
    d.required_times.clear();
    d.node_times = {0.0};  // the nodes the seed holds configurations at (in the piece's time)
    for (const double t : times)
      if (t > a + 1e-9 && t < b - 1e-9) d.node_times.push_back((t - a) / (b - a));
    d.node_times.push_back(1.0);
    const deform::DeformOutcome r = deform::deform_path(chain, task.window(a, b), to_window(piece, a, b), d, control.stop);
    out_piece.converged = r.converged && r.stayed_in_class;
    out_piece.cost = r.cost / (b - a);  // (3.2) over [a, b]
    if (!out_piece.converged) out_piece.message = std::string(deform::to_string(r.status)) + " " + r.message;
    return out_piece;
  };

  // the nodes of a complete deformation: in every gap between events (Step 5, and the window bounds)
  const std::vector<double> deform_node_times = rikc_node_times(out.event_times, options.deform.nodes, options.min_event_gap);

  // Steps 2-3: the sub-task classes and their optima on windows (sub-tasks shorter than
  // min_event_gap have none: their cost counts 0)
  std::vector<double> ends{0.0};
  for (const double e : out.event_times)
    if (e > 0.0 && e < 1.0) ends.push_back(e);
  ends.push_back(1.0);
  struct SubtaskClass {
    size_t window = 0;
    int manifold = 0, path = -1;
    size_t route = 0;  // the first route in it: its joint path is the seed
    double optimum = 0.0;
    bool converged = false;
    PieceOptimum piece;  // the optimum's deformation (its piece, for the bound repair)
  };
  std::vector<SubtaskClass> classes;
  std::vector<std::vector<int>> route_classes(n);
  {
    const auto t_sub = std::chrono::steady_clock::now();
    for (size_t w = 0; w + 1 < ends.size(); ++w) {
      if (ends[w + 1] - ends[w] <= options.min_event_gap) continue;
      const double tm = 0.5 * (ends[w] + ends[w + 1]);
      TaskVector x;
      task.evaluate(tm, x);
      const auto paths = manifolds.feasible_paths(x, 4096);
      const Vector2 p(x[0], x[1]);
      std::map<std::pair<int, int>, int> class_of;  // (manifold, feasible path) -> class, in this window
      for (size_t r = 0; r < n; ++r) {
        const arms::RikcNodeSide at = arms::rikc_route_point(roadmap, routes[r], tm);
        const auto m = manifolds.manifold(p, at.manifold);
        const double o = wrap_to_period(at.psi - m.psi_lower, kTwoPi);
        int path = -1;
        for (size_t k = 0; k < paths.size() && path < 0; ++k) {
          if (paths[k].manifold != at.manifold) continue;
          const double lo = wrap_to_period(paths[k].lower.psi - m.psi_lower, kTwoPi), hi = wrap_to_period(paths[k].upper.psi - m.psi_lower, kTwoPi);
          if (o >= std::min(lo, hi) - 1e-9 && o <= std::max(lo, hi) + 1e-9) path = static_cast<int>(k);
        }
        // (a point in no sampled path: a class of its own)
        const auto known = path >= 0 ? class_of.find({at.manifold, path}) : class_of.end();
        const int id = known != class_of.end() ? known->second : static_cast<int>(classes.size());
        if (id == static_cast<int>(classes.size())) {
          classes.push_back({w, at.manifold, path, r, 0.0, false, {}});
          if (path >= 0) class_of[{at.manifold, path}] = id;
        }
        route_classes[r].push_back(id);
      }
    }
    out.subtask_classes = static_cast<int>(classes.size());
    report("steps 2-3", std::to_string(classes.size()) + " sub-task classes in " + std::to_string(ends.size() - 1) + " sub-tasks", 0,
           static_cast<double>(classes.size()));
    std::atomic<size_t> done{0};
    parallel(classes.size(), [&](size_t c) {
      auto& sc = classes[c];
      const double len = ends[sc.window + 1] - ends[sc.window], margin = std::min(options.window_margin, 0.1 * len);
      const double a = ends[sc.window] + margin, b = ends[sc.window + 1] - margin;
      const int nodes = std::max(options.subtask_nodes, static_cast<int>(std::lround((b - a) * (options.deform.nodes - 1))) + 1);
      std::vector<double> times;
      for (int j = 0; j < nodes; ++j) times.push_back(a + (b - a) * j / (nodes - 1));
      PieceOptimum r = piece_optimum(arms::rikc_route_seed(manifolds, task, roadmap, routes[sc.route], false, times), times, 0.5 * len);
      if (options.dp_seed) {
        // and from the class's cheapest grid path on the sub-task: a sub-task optimum stands for
        // its class's minimum, which a deformation from the midline can miss by far (gamma = 8:
        // 5.28 where a cycle of the class pays 0.30); the lower, the safer
        const auto dp = rikc_route_dp_piece(manifolds, task, roadmap, routes[sc.route], options.deform.criterion, a, b, 2,
                                            out.event_times, times, options.dp);
        if (dp.found) {
          const PieceOptimum other = piece_optimum(dp.path, times, 0.5 * len);
          if (other.converged && (!r.converged || other.cost < r.cost)) r = other;
        }
      }
      sc.converged = r.converged;
      sc.optimum = r.converged ? r.cost : 0.0;  // a failure bounds nothing: 0
      sc.piece = r;
      const std::lock_guard lock(mutex);
      report("steps 2-3", "sub-task [" + std::to_string(a) + ", " + std::to_string(b) + "] manifold " + std::to_string(sc.manifold) +
                              ": " + std::to_string(sc.optimum) + (sc.converged ? "" : " (not converged: bound 0: " + r.message + ")"),
             static_cast<double>(++done), static_cast<double>(classes.size()));
    });
    for (const auto& c : classes) out.subtask_failures += c.converged ? 0 : 1;
    out.subtask_seconds = since(t_sub);
  }

  // The window bounds: the free-end optimum over `bound_window` consecutive sub-tasks of a route,
  // continuous at the events inside, bounds the route there; any partition of its sub-tasks into
  // such windows (the thesis's sub-task optimum where a piece is one sub-task) sums to a lower bound
  // of the route (the cost (3.2) is an integral of a non-negative rate). A route's bound is the
  // largest over the partitions of offsets 0 .. bound_window - 1, and never below the sub-task
  // bound; a window without a converged optimum in class counts as its sub-tasks' sum. Computed
  // for every route before Step 5, so that they do not depend on the thread count. Its pieces (the windows of `width` sub-tasks) and their optima, then the routes' bounds from
  // the sub-task and window optima (compute_bounds, again whenever a witness repairs an optimum)
  const size_t width = static_cast<size_t>(options.bound_window);
  struct Window {
    size_t route = 0;  // the first route with these classes: its joint path is the seed
    size_t k0 = 0, len = 0;
    PieceOptimum optimum;
  };
  std::vector<Window> windows;
  std::map<std::vector<int>, size_t> window_of;  // (k0, then the classes) -> window
  // each route's partitions: per offset, its pieces as (k0, len)
  const auto pieces_of = [&](size_t r, size_t offset) {
    std::vector<std::pair<size_t, size_t>> out_pieces;
    const size_t K = route_classes[r].size();
    size_t k = 0;
    if (offset > 0) out_pieces.push_back({0, std::min(offset, K)}), k = std::min(offset, K);
    for (; k < K; k += width) out_pieces.push_back({k, std::min(width, K - k)});
    return out_pieces;
  };
  const auto key_of = [&](size_t r, size_t k0, size_t len) {
    std::vector<int> key{static_cast<int>(k0)};
    for (size_t k = k0; k < k0 + len; ++k) key.push_back(route_classes[r][k]);
    return key;
  };
  for (size_t r = 0; r < n; ++r)
    for (size_t o = 0; o < width; ++o)
      for (const auto& [k0, len] : pieces_of(r, o)) {
        if (len < 2) continue;
        if (window_of.emplace(key_of(r, k0, len), windows.size()).second) windows.push_back({r, k0, len, {}});
      }
  // the windows' times: their ends, a margin inside the events, and the complete deformation's nodes
  const auto window_ends = [&](const Window& w) {
    const auto& first = classes[static_cast<size_t>(route_classes[w.route][w.k0])];
    const auto& last = classes[static_cast<size_t>(route_classes[w.route][w.k0 + w.len - 1])];
    const double from = ends[first.window], to = ends[last.window + 1];
    return std::array<double, 4>{from, from + std::min(options.window_margin, 0.1 * (ends[first.window + 1] - from)),
                                 to - std::min(options.window_margin, 0.1 * (to - ends[last.window])), to};
  };
  std::vector<double> bound(n, 0.0), subtask_bound(n, 0.0);
  const auto compute_bounds = [&] {
    for (size_t r = 0; r < n; ++r) {
      subtask_bound[r] = 0.0;
      for (const int c : route_classes[r]) subtask_bound[r] += classes[static_cast<size_t>(c)].optimum;
      bound[r] = subtask_bound[r];
    }
    if (windows.empty()) return;
    for (size_t r = 0; r < n; ++r)
      for (size_t o = 0; o < width; ++o) {
        double sum = 0.0;
        for (const auto& [k0, len] : pieces_of(r, o)) {
          double singles = 0.0;
          for (size_t k = k0; k < k0 + len; ++k) singles += classes[static_cast<size_t>(route_classes[r][k])].optimum;
          const PieceOptimum* piece = len >= 2 ? &windows[window_of.at(key_of(r, k0, len))].optimum : nullptr;
          // (a window's optimum less its relative discretisation error: window and complete path
          // refine their nodes apart)
          sum += piece && piece->converged ? std::max(singles, piece->cost * (1.0 - options.window_bound_margin)) : singles;
        }
        bound[r] = std::max(bound[r], sum);
      }
  };

  if (options.bound_window >= 2 && n > 0) {
    const auto t_win = std::chrono::steady_clock::now();
    report("windows", std::to_string(windows.size()) + " window bounds of " + std::to_string(width) + " sub-tasks", 0,
           static_cast<double>(windows.size()));
    std::atomic<size_t> done{0};
    parallel(windows.size(), [&](size_t i) {
      Window& w = windows[i];
      const auto [from, a, b, to] = window_ends(w);
      // the complete deformation's nodes inside the window (none at an event), and its ends
      std::vector<double> times{a};
      for (const double t : deform_node_times)
        if (t > a + 1e-9 && t < b - 1e-9) times.push_back(t);
      times.push_back(b);
      // the smaller of the deformations from the followed midlines and from the cheapest grid path
      // of the window's classes (dp_seed; a window optimum stands for its classes' minimum: the
      // lower, the safer)
      const auto& route = routes[w.route];
      w.optimum = piece_optimum(arms::rikc_route_seed(manifolds, task, roadmap, route, false, times), times, 0.5 * (to - from));
      if (options.dp_seed) {
        const auto dp = rikc_route_dp_piece(manifolds, task, roadmap, route, options.deform.criterion, a, b, 2,
                                            out.event_times, times, options.dp);
        if (dp.found) {
          const PieceOptimum other = piece_optimum(dp.path, times, 0.5 * (to - from));
          if (other.converged && (!w.optimum.converged || other.cost < w.optimum.cost)) w.optimum = other;
        }
      }
      const std::lock_guard lock(mutex);
      report("windows", "window [" + std::to_string(a) + ", " + std::to_string(b) + "] of route " + routes[w.route].text + ": " +
                            (w.optimum.converged ? std::to_string(w.optimum.cost) : "not converged (its sub-tasks' sum): " + w.optimum.message),
             static_cast<double>(++done), static_cast<double>(windows.size()));
    });
    for (const auto& w : windows) out.window_failures += w.optimum.converged ? 0 : 1;
    out.window_bounds = static_cast<int>(windows.size());
    out.window_seconds = since(t_win);
  }
  compute_bounds();
  std::vector<size_t> order(n);
  for (size_t r = 0; r < n; ++r) order[r] = r;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return bound[a] < bound[b]; });

  // Steps 4-5: in increasing bound, each route deformed unless its bound is no better than the
  // best cost so far (the best can only fall, so such a route stays culled at the end)
  deform::DeformOptions deform = options.deform;
  deform.node_times = deform_node_times;
  deform.required_times.clear();
  out.routes.resize(n);
  // a seed of a route with fixed ends starts (ends) at the fixed configuration: the route's feasible
  // path there holds it, so the seed stays on the route's paths
  const auto hold_fixed_ends = [&](std::vector<instant::PathSample>& seed) {
    if (seed.empty()) return;
    if (fixed[0]) seed.front().q = *fixed[0];
    if (fixed[1]) seed.back().q = *fixed[1];
  };
  // whether feasible path `path` (an index of feasible_paths at t) of `manifold` lies within
  // kOnLimit rad of psi
  constexpr double kOnLimit = 1e-3;
  const auto near_path = [&](double t, int manifold, double psi, int path) {
    TaskVector x;
    task.evaluate(t, x);
    const auto m = manifolds.manifold(Vector2(x[0], x[1]), manifold);
    const auto paths = manifolds.feasible_paths(x, 4096);
    if (path < 0 || path >= static_cast<int>(paths.size()) || paths[static_cast<size_t>(path)].manifold != manifold) return false;
    const double o = wrap_to_period(psi - m.psi_lower, kTwoPi);
    const auto& fp = paths[static_cast<size_t>(path)];
    const double lo = wrap_to_period(fp.lower.psi - m.psi_lower, kTwoPi), hi = wrap_to_period(fp.upper.psi - m.psi_lower, kTwoPi);
    return o >= std::min(lo, hi) - kOnLimit && o <= std::max(lo, hi) + kOnLimit;
  };
  // "" when the path lies on the route's feasible path at every sub-task's middle (at the dense
  // mesh's sample nearest to it), else where it does not
  const auto class_slip = [&](size_t route_index, const Samples& path) -> std::string {
    if (path.empty()) return "";
    for (const int c : route_classes[route_index]) {
      const auto& sc = classes[static_cast<size_t>(c)];
      if (sc.path < 0) continue;
      const double tm = 0.5 * (ends[sc.window] + ends[sc.window + 1]);
      const auto it = std::min_element(path.begin(), path.end(), [&](const auto& u, const auto& v) { return std::abs(u.t - tm) < std::abs(v.t - tm); });
      TaskVector x;
      task.evaluate(it->t, x);
      const Vector2 p(x[0], x[1]);
      const Eigen::Vector3d qp(it->q[0], it->q[1], it->q[2]);
      const auto elbow = manifolds.elbow_of(p, qp, 1e-2);  // (the dense mesh is off the task by the spline's error between nodes; the poses differ by far more)
      const int manifold = elbow ? manifolds.manifold_id(p, *elbow, qp.sum()) : 0;
      // (on no feasible path: a path riding a limit passes it by the spline's violation between
      // the nodes; the route's path then counts where it lies within kOnLimit rad of psi)
      int at = manifold > 0 ? path_at(it->t, manifold, qp.sum()) : -1;
      if (at < 0 && manifold == sc.manifold && near_path(it->t, manifold, qp.sum(), sc.path)) at = sc.path;
      if (manifold != sc.manifold || at != sc.path)
        return "left its class: at t = " + std::to_string(it->t) + " on manifold " + std::to_string(manifold) + " feasible path " +
               std::to_string(at) + ", the route's is manifold " + std::to_string(sc.manifold) + " path " + std::to_string(sc.path);
    }
    return "";
  };
  std::atomic<size_t> finished{0};
  double best_so_far = std::numeric_limits<double>::infinity();
  const auto t_deform = std::chrono::steady_clock::now();
  const auto deform_route = [&](size_t i) {
    const auto& route = routes[order[i]];
    RikcRouteOutcome& r = out.routes[i];
    r.route = route.text;
    r.elbow = route.elbow;
    r.cyclic = route.cyclic;
    r.lower_bound = bound[order[i]];
    r.subtask_bound = subtask_bound[order[i]];
    {
      const std::lock_guard lock(mutex);
      if (options.cull && r.lower_bound >= best_so_far) return;
    }
    const auto t_route = std::chrono::steady_clock::now();
    {
      // (a slow deformation is told from a stuck one by the line it started with)
      const std::lock_guard lock(mutex);
      report("step 5", "deforming route " + route.text + " (bound " + std::to_string(r.lower_bound) + ", " +
                           std::to_string(deform_node_times.size()) + " nodes before refinement)",
             static_cast<double>(finished.load()), static_cast<double>(n));
    }
    // the DP seed first; where its deformation does not converge in class, the midline seed too,
    // then the DP seed at twice the nodes (sharing the route's time budget); the best kept
    const TerminationCondition route_stop = control.stop.within(options.route_time_budget);
    // the class check on the sub-tasks: at each sub-task's middle the deformed path lies on the
    // route's feasible path there (Sec. 4.5.2: a route is its sequence of feasible paths); a path
    // that slipped to another between its nodes (past a pinch, where no node lies on a bound and
    // no singular configuration is met) is not a local optimum of the route's class
    const auto checked = [&](deform::DeformOutcome x) {
      if (x.status == deform::DeformStatus::kConverged && x.stayed_in_class) {
        std::string slip = class_slip(order[i], x.path);
        if (!slip.empty()) x.stayed_in_class = false, x.message = std::move(slip);
      }
      return x;
    };
    const auto in_class = [](const deform::DeformOutcome& x) {
      return x.status == deform::DeformStatus::kConverged && std::isfinite(x.cost) && x.stayed_in_class;
    };
    deform::DeformOutcome d;
    r.seed = options.dp_seed ? "dp" : "midline";
    bool have_dp = false;
    if (options.dp_seed) {
      // (a route the DP finds no finite-cost path through: the midline seed alone)
      auto dp = rikc_route_dp_seed(manifolds, task, roadmap, route, deform.criterion, periodic, out.event_times,
                                   deform.node_times, options.dp);
      if (dp.found) {
        r.dp_cost = dp.cost;
        hold_fixed_ends(dp.path);
        d = checked(deform::deform_path(chain, task, dp.path, deform, route_stop));
        have_dp = true;
      }
    }
    const auto retry = [&](const std::string& next) {
      const std::lock_guard lock(mutex);
      report("step 5", "route " + route.text + ": " + (std::isfinite(d.cost) ? std::to_string(d.cost) : std::string("no finite cost")) + " " +
                           std::string(deform::to_string(d.status)) + (in_class(d) || d.stayed_in_class ? "" : " (left its class)") + " after " +
                           std::to_string(d.nodes) + " nodes, " + std::to_string(static_cast<int>(since(t_route))) + " s; again from " + next,
             static_cast<double>(finished.load()), static_cast<double>(n));
    };
    if (!have_dp || (!in_class(d) && !route_stop.should_stop())) {
      if (have_dp) retry("the midlines");
      auto seed = arms::rikc_route_seed(manifolds, task, roadmap, route, periodic, deform.node_times);
      hold_fixed_ends(seed);
      deform::DeformOutcome m = checked(deform::deform_path(chain, task, seed, deform, route_stop));
      if (!have_dp || in_class(m) || (!in_class(d) && m.cost < d.cost)) {
        d = std::move(m);
        r.seed = "midline";
      }
    }
    if (options.dp_seed && !in_class(d) && !route_stop.should_stop()) {
      // neither converged in class (a refined node the spline had taken off the task, or Ipopt's
      // limit): the DP seed again at twice the node density, which the refinement may not reach
      retry("the DP seed at twice the nodes");
      deform::DeformOptions fine = deform;
      fine.node_times = rikc_node_times(out.event_times, 2 * options.deform.nodes - 1, options.min_event_gap);
      auto dp = rikc_route_dp_seed(manifolds, task, roadmap, route, deform.criterion, periodic, out.event_times, fine.node_times, options.dp);
      if (dp.found) {
        hold_fixed_ends(dp.path);
        deform::DeformOutcome m = checked(deform::deform_path(chain, task, dp.path, fine, route_stop));
        if (in_class(m) || (!in_class(d) && std::isfinite(m.cost) && !(m.cost >= d.cost))) {
          d = std::move(m);
          r.seed = "dp_fine";
        }
      }
    }
    r.deformed = true;
    r.seed_cost = d.cost_initial;
    r.cost = d.cost;
    r.status = d.status;
    r.converged = d.status == deform::DeformStatus::kConverged && std::isfinite(d.cost);
    r.stayed_in_class = d.stayed_in_class;
    r.nodes = d.nodes;
    r.iterations = d.iterations;
    r.dense_after_sparse = d.dense_after_sparse;
    r.max_limit_violation = d.max_limit_violation;
    r.message = d.message;
    r.path = d.path;
    r.turns = turns_of(d.path);
    r.seconds = since(t_route);
    const std::lock_guard lock(mutex);
    if (r.converged && r.stayed_in_class) best_so_far = std::min(best_so_far, r.cost);
    report("step 5", "route " + r.route + " (bound " + std::to_string(r.lower_bound) + "): " + (std::isfinite(r.cost) ? std::to_string(r.cost) : std::string("no finite cost")) +
                         (r.converged ? "" : " (not converged)") + ", " + std::to_string(r.nodes) + " nodes",
           static_cast<double>(++finished), static_cast<double>(n));
  };
  // every route named and bounded, also those a stop leaves undeformed
  for (size_t i = 0; i < n; ++i) {
    auto& r = out.routes[i];
    r.route = routes[order[i]].text;
    r.elbow = routes[order[i]].elbow;
    r.cyclic = routes[order[i]].cyclic;
    r.lower_bound = bound[order[i]];
    r.subtask_bound = subtask_bound[order[i]];
  }
  parallel(n, deform_route);
  // The best as one thread would have it: the routes in increasing bound, each counted unless its
  // bound is no better than the best of those before it. A route a thread deformed before the best
  // was known and that one thread would have culled is speculative: no witness, not the best.
  std::vector<bool> speculative(n, false);
  const auto settle = [&] {
    std::vector<size_t> by_bound(n);
    for (size_t i = 0; i < n; ++i) by_bound[i] = i;
    std::stable_sort(by_bound.begin(), by_bound.end(), [&](size_t a, size_t b) { return out.routes[a].lower_bound < out.routes[b].lower_bound; });
    double b = std::numeric_limits<double>::infinity();
    for (const size_t i : by_bound) {
      const auto& r = out.routes[i];
      if (!r.deformed) continue;
      speculative[i] = options.cull && r.lower_bound >= b;
      if (!speculative[i] && r.converged && r.stayed_in_class) b = std::min(b, r.cost);
    }
    best_so_far = b;
  };
  settle();

  // Bound repair: every path deformed, converged and in its class is a witness. Its cost over a
  // sub-task (window) piece bounds its class's minimum there from above, so a piece optimum above
  // it was a local optimum, not the minimum the bound assumes (gamma = 8: the cycle of 32.634
  // pays 1.95 on a window whose optimum was 5.54). The piece is then deformed again from the
  // witness's path (free ends, the same nodes): the optimum falls to the smaller of the witness's
  // cost and that deformation's (a local minimum next to the witness: the class's minimum can lie
  // below the witness too). The bounds are recomputed, and the routes culled by the old bounds
  // whose new bound lies below the best are deformed, round after round until no optimum falls.
  // The witness's cost over a piece is (3.2) on its dense mesh (rikc_path_cost); it lowers an
  // optimum only by more than kRepairTolerance (relative) of it, the difference between the mesh
  // sum and the spline's quadrature of one path (RikcRouteSolve.TheGamma2CrankIsCertified...: within 1e-4 on the whole cycle).
  constexpr double kRepairTolerance = 1e-3;
  std::vector<bool> witnessed(n, false);
  for (int round = 1; !control.stop.should_stop(); ++round) {
    bool lowered = false;
    struct Repair {
      PieceOptimum* piece = nullptr;
      size_t witness = 0;  // in out.routes: the cheapest witness over the piece this round
      double cost = 0.0;
      PieceOptimum again;  // deformed from the witness's path
    };
    std::vector<Repair> repairs;  // (in the witnesses' order: deterministic)
    std::map<const PieceOptimum*, size_t> repair_of;
    const auto repair = [&](PieceOptimum& piece, size_t witness) {
      if (!piece.converged || !(piece.to > piece.from)) return;
      const double w = rikc_path_cost(chain, options.deform.criterion, out.routes[witness].path, piece.from, piece.to);
      if (!(w < piece.cost * (1.0 - kRepairTolerance))) return;
      const auto [it, fresh] = repair_of.emplace(&piece, repairs.size());
      if (fresh) repairs.push_back({&piece, witness, w, {}});
      else if (w < repairs[it->second].cost) repairs[it->second].witness = witness, repairs[it->second].cost = w;
    };
    for (size_t i = 0; i < n; ++i) {
      const auto& r = out.routes[i];
      // (a speculative route is no witness, so that the bounds do not depend on the thread count;
      // it is one once its bound falls below the best)
      if (witnessed[i] || speculative[i] || !(r.deformed && r.converged && r.stayed_in_class)) continue;
      witnessed[i] = true;
      if (r.cost < r.lower_bound - 1e-6 * std::max(1.0, r.cost)) ++out.bound_violations;
      for (const int c : route_classes[order[i]]) repair(classes[static_cast<size_t>(c)].piece, i);
      if (!windows.empty())
        for (size_t o = 0; o < width; ++o)
          for (const auto& [k0, len] : pieces_of(order[i], o))
            if (len >= 2) repair(windows[window_of.at(key_of(order[i], k0, len))].optimum, i);
    }
    // (the deformation's piece runs between the witness's samples just inside the piece's times,
    // so it can be a little shorter than [from, to]: its optimum bounds the classes there all the
    // same, the rate of (3.2) being non-negative, and the piece takes its ends)
    parallel(repairs.size(), [&](size_t k) {
      Repair& rp = repairs[k];
      rp.again = piece_optimum(out.routes[rp.witness].path, rp.piece->times, rp.piece->min_length);
    });
    for (const Repair& rp : repairs) {
      PieceOptimum& piece = *rp.piece;
      const bool deeper = rp.again.converged && rp.again.cost < rp.cost;
      report("step 5", "bound repair: the optimum on [" + std::to_string(piece.from) + ", " + std::to_string(piece.to) + "], " +
                           std::to_string(piece.cost) + ", falls to route " + out.routes[rp.witness].route + "'s " +
                           std::to_string(rp.cost) + (deeper ? ", deformed from it to " + std::to_string(rp.again.cost) : ""),
             0, 1);
      if (deeper) {
        piece = rp.again;
      } else {
        piece.cost = rp.cost;
      }
      lowered = true, ++out.bound_repairs;
      out.deepened_repairs += deeper ? 1 : 0;
    }
    if (!lowered) break;
    for (auto& c : classes) c.optimum = c.piece.converged ? c.piece.cost : 0.0;
    compute_bounds();
    for (size_t i = 0; i < n; ++i) {
      out.routes[i].lower_bound = bound[order[i]];
      out.routes[i].subtask_bound = subtask_bound[order[i]];
    }
    settle();  // (the repaired bounds can make a speculative route count: a witness next round)
    std::vector<size_t> again;
    for (size_t i = 0; i < n; ++i)
      if (!out.routes[i].deformed && (!options.cull || out.routes[i].lower_bound < best_so_far)) again.push_back(i);
    std::stable_sort(again.begin(), again.end(), [&](size_t a, size_t b) { return out.routes[a].lower_bound < out.routes[b].lower_bound; });
    report("step 5", "bound repair, round " + std::to_string(round) + ": " + std::to_string(again.size()) + " routes below the best", 0,
           static_cast<double>(again.size()));
    out.repaired_routes += static_cast<long>(again.size());
    parallel(again.size(), [&](size_t k) { deform_route(again[k]); });
    settle();
  }
  // a route's outcome as culled: its name and bounds only
  const auto forget_deformation = [](RikcRouteOutcome& r) {
    RikcRouteOutcome culled;
    culled.route = r.route;
    culled.elbow = r.elbow;
    culled.cyclic = r.cyclic;
    culled.lower_bound = r.lower_bound;
    culled.subtask_bound = r.subtask_bound;
    r = std::move(culled);
  };
  // (a speculative route's deformation is timing: not reported)
  for (size_t i = 0; i < n; ++i)
    if (speculative[i]) {
      forget_deformation(out.routes[i]);
    }
  // (the routes in increasing repaired bound)
  std::stable_sort(out.routes.begin(), out.routes.end(), [](const auto& a, const auto& b) { return a.lower_bound < b.lower_bound; });
  out.deform_seconds = since(t_deform);
  out.terminated = control.stop.should_stop();
  // the outcome, independent of the order the threads finished in: the best of the converged,
  // then every route with a bound below it counts as searched (deformed) or not
  std::vector<int> good;
  for (size_t i = 0; i < n; ++i)
    if (out.routes[i].deformed && out.routes[i].converged && out.routes[i].stayed_in_class) good.push_back(static_cast<int>(i));
  std::stable_sort(good.begin(), good.end(), [&](int a, int b) { return out.routes[static_cast<size_t>(a)].cost < out.routes[static_cast<size_t>(b)].cost; });
  const double best = good.empty() ? std::numeric_limits<double>::infinity() : out.routes[static_cast<size_t>(good.front())].cost;
  for (size_t i = 0; i < n; ++i) {
    auto& r = out.routes[i];
    if (options.cull && r.lower_bound >= best && !(good.size() && static_cast<int>(i) == good.front())) {
      // culled by the final best: whether a thread deformed it before the best was known is
      // timing, so its deformation is not reported
      forget_deformation(r);
      continue;
    }
    ++out.promising;
    if (!r.deformed || !r.converged) ++out.not_converged;
    else if (!r.stayed_in_class) ++out.left_class;
    if (!(r.deformed && r.converged && r.stayed_in_class)) out.lower_bound_not_deformed = std::min(out.lower_bound_not_deformed, r.lower_bound);
  }
  good.erase(std::remove_if(good.begin(), good.end(), [&](int i) { return !out.routes[static_cast<size_t>(i)].deformed; }), good.end());
  for (const int i : good) {
    const auto& r = out.routes[static_cast<size_t>(i)];
    RikcLocalOptimum* same = nullptr;
    for (auto& o : out.local_optima)
      if (o.elbow == r.elbow && o.turns == r.turns && std::abs(o.cost - r.cost) <= options.same_optimum * std::max(1.0, std::abs(o.cost)))
        same = &o;
    if (same) {
      same->routes.push_back(i);
    } else {
      out.local_optima.push_back({r.cost, r.elbow, r.turns, {i}});
    }
    auto& b = out.best_by_elbow[static_cast<size_t>(r.elbow)];
    if (b < 0) b = i;
    if (out.best < 0) out.best = i;
  }
  if (out.best >= 0) out.best_cost = best;
  out.gap = std::isfinite(out.lower_bound_not_deformed) ? best - out.lower_bound_not_deformed : 0.0;
  out.certified = out.best >= 0 && !out.terminated && out.promising > 0 && out.not_converged == 0 && out.left_class == 0;
  out.seconds = since(t0);
  return out;
}

}  // namespace bb::global
