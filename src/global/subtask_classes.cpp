#include "global/subtask_classes.hpp"

#include "core/stopwatch.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

namespace bb::global {
namespace {
using Clock = std::chrono::steady_clock;
}  // namespace

std::vector<JointVector> node_samples(const selfmotion::SelfMotionPath& path, int n, double offset) {
  std::vector<JointVector> out;
  for (int i = 0; i < n; ++i) {
    const double f = path.closed() ? static_cast<double>(i) / n
                     : n == 1      ? 0.5
                                   : offset + (1.0 - 2.0 * offset) * i / (n - 1);
    out.push_back(path.configuration(path.lower_bound() + f * path.length()));
  }
  return out;
}

void SubtaskSearchOptions::validate() const {
  if (samples_per_node < 1) throw InvalidInput("bb.samples_per_node: expected at least 1");
  if (!(bound_offset > 0.0 && bound_offset < 0.5)) throw InvalidInput("bb.bound_offset: expected a number in (0, 0.5)");
  if (seeds_per_class < 1) throw InvalidInput("bb.seeds_per_class: expected at least 1");
  if (nodes < 3) throw InvalidInput("bb.subtask_nodes: expected at least 3");
  if (!(extra_seed_factor >= 1.0)) throw InvalidInput("bb.extra_seed_factor: expected a number >= 1");
  if (!(optimum_tolerance > 0.0)) throw InvalidInput("bb.optimum_tolerance: expected a positive number");
}

std::optional<Samples> free_path(GlobalProblem& problem, double t_from, const JointVector& q, double t_to) {
  instant::InstantaneousOptions o;
  o.criterion = problem.criterion;
  o.t_start = t_from;
  o.t_stop = t_to;
  instant::InstantaneousPlanner planner(problem.chain, problem.task, o);
  auto r = planner.plan(q, problem.stop);
  if (!r.completed()) return std::nullopt;
  if (r.samples.front().t > r.samples.back().t) std::reverse(r.samples.begin(), r.samples.end());
  return std::move(r.samples);
}

namespace {

constexpr double kPi = std::numbers::pi;

// The self-motion manifold at t traced from connection path `landmark` in the positive orientation,
// with the arc length at which it passes the other connection path (C1) and a circle coordinate.
struct Circle {
  const selfmotion::SelfMotionPath* path = nullptr;  ///< kept by the problem (connection_self_motion)
  double psi_other = -1.0;  ///< where the other connection path lies on it (-1: another manifold)
  [[nodiscard]] double theta(const JointVector& q) const {
    const double L = path->length();
    double psi = std::fmod(path->project(q).psi - path->lower_bound(), L);
    if (psi < 0) psi += L;
    if (psi_other < 0) return 2 * kPi * psi / L;
    return psi < psi_other ? kPi * psi / psi_other : kPi + kPi * (psi - psi_other) / (L - psi_other);
  }
  /// the arc length from the landmark at circle coordinate theta in [0, 2 pi)
  [[nodiscard]] double psi_of(double th) const {
    const double L = path->length();
    if (psi_other < 0) return th / (2 * kPi) * L;
    return th < kPi ? th / kPi * psi_other : psi_other + (th - kPi) / kPi * (L - psi_other);
  }
  [[nodiscard]] JointVector at(double theta) const {
    double th = std::fmod(theta, 2 * kPi);
    if (th < 0) th += 2 * kPi;
    return path->configuration(path->lower_bound() + psi_of(th));
  }
};

std::optional<Circle> circle_at(GlobalProblem& problem, int sheet, int landmark, double t) {
  const auto& path = problem.connection_self_motion(sheet, landmark, t);  // traced once per (sheet, landmark, t)
  if (!path.closed()) return std::nullopt;
  Circle c{&path, -1.0};
  if (problem.model.connection_paths(sheet) >= 2) {
    TaskVector x;
    problem.task.evaluate(t, x);
    const JointVector other = problem.model.connection_configuration(sheet, 1 - landmark, x);
    const auto pr = c.path->project(other);
    if (pr.distance < 1e-6) {
      c.psi_other = std::fmod(pr.psi - c.path->lower_bound() + c.path->length(), c.path->length());
    }
  }
  return c;
}

// Signed count of the points a + 2 pi n strictly passed going from th0 to th1.
int passes(double th0, double th1, double a) {
  auto below = [&](double th) { return static_cast<int>(std::floor((th - a) / (2 * kPi))); };
  return below(th1) - below(th0);
}

// The circle coordinate a sweep from th1 ends on: th2_base plus the whole turns that make the
// class's crossings (landmark 0 at the connection path the circles are traced from, pi at the other)
std::optional<double> swept_theta(double th1, double th2_base, const std::array<int, 2>& crossings, int landmark,
                                  bool two_landmarks) {
  for (int m = -3; m <= 3; ++m) {
    const double th = th2_base + 2 * kPi * m;
    std::array<int, 2> h{};
    h[static_cast<size_t>(landmark)] = passes(th1, th, 0.0);
    if (two_landmarks) h[static_cast<size_t>(1 - landmark)] = passes(th1, th, kPi);
    if (h == crossings) return th;
  }
  return std::nullopt;
}

// The arc length (the self-motion path's parameter) from circle coordinate th0 to th1, whole turns included.
double circle_arc(const Circle& c, double th0, double th1) {
  auto unwrapped = [&](double th) {
    const double turns = std::floor(th / (2 * kPi));
    return turns * c.path->length() + c.psi_of(th - 2 * kPi * turns);
  };
  return std::abs(unwrapped(th1) - unwrapped(th0));
}

// The circles of coregular sub-task k at t (one per connection path on the cylinders of C2, one for both in C1).
std::vector<std::optional<Circle>> circles_at(GlobalProblem& problem, int k, double t) {
  const auto& s = problem.subtask(k);
  const int paths = problem.model.connection_paths(s.sheet);
  std::vector<std::optional<Circle>> out;
  for (int j = 0; j < (paths >= 2 && problem.model.manifold_count(s.sheet) == 2 ? 2 : 1); ++j)
    out.push_back(circle_at(problem, s.sheet, j, t));
  return out;
}

}  // namespace

std::vector<std::vector<double>> sweep_arcs(GlobalProblem& problem, int k, const std::vector<JointVector>& qa,
                                            const std::vector<JointVector>& qb, const std::array<int, 2>& crossings,
                                            double end_fraction) {
  constexpr double kNone = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> arcs(qa.size(), std::vector<double>(qb.size(), kNone));
  const auto& s = problem.subtask(k);
  if (problem.model.connection_paths(s.sheet) == 0) return arcs;
  const double dt = s.t1 - s.t0;
  const double t_a = s.t0 + end_fraction * dt, t_b = s.t1 - end_fraction * dt;
  const auto ca = circles_at(problem, k, t_a), cb = circles_at(problem, k, t_b);
  // sweep_subtask tries the circles in order and fails at the first one missing at either time
  size_t usable = 0;
  while (usable < ca.size() && ca[usable] && cb[usable]) ++usable;
  // where each free end path meets the circles: (circle, theta), circle -1 when on none
  auto place = [&](const std::vector<std::optional<Circle>>& circles, double t_end, const JointVector& q, double t_to) {
    std::pair<int, double> out{-1, 0.0};
    const auto path = free_path(problem, t_end, q, t_to);
    if (!path) return out;
    const JointVector& at = t_to > t_end ? path->back().q : path->front().q;
    for (size_t j = 0; j < usable; ++j)
      if (circles[j]->path->project(at).distance < 1e-5) return std::pair<int, double>{static_cast<int>(j), circles[j]->theta(at)};
    return out;
  };
  std::vector<std::pair<int, double>> a_on, b_on;
  for (const auto& q : qa) a_on.push_back(place(ca, s.t0, q, t_a));
  for (const auto& q : qb) b_on.push_back(place(cb, s.t1, q, t_b));
  for (size_t i = 0; i < qa.size(); ++i)
    for (size_t j = 0; j < qb.size(); ++j) {
      const int landmark = a_on[i].first;
      if (landmark < 0 || b_on[j].first != landmark) continue;
      const auto& c1 = *ca[static_cast<size_t>(landmark)];
      const auto& c2 = *cb[static_cast<size_t>(landmark)];
      const bool two_landmarks = c1.psi_other >= 0 && c2.psi_other >= 0;
      if (const auto th = swept_theta(a_on[i].second, b_on[j].second, crossings, landmark, two_landmarks))
        arcs[i][j] = circle_arc(c1, a_on[i].second, *th);
    }
  return arcs;
}

namespace {

std::optional<Samples> plan_sweep(GlobalProblem& problem, int k, const JointVector& qa, const JointVector& qb,
                                  const std::array<int, 2>& crossings, double end_fraction) {
  const auto& s = problem.subtask(k);
  if (problem.model.connection_paths(s.sheet) == 0) return std::nullopt;
  const double dt = s.t1 - s.t0;
  const double t_a = s.t0 + end_fraction * dt, t_b = s.t1 - end_fraction * dt;
  const auto head = free_path(problem, s.t0, qa, t_a);
  auto tail = free_path(problem, s.t1, qb, t_b);
  if (!head || !tail) return std::nullopt;
  const JointVector q1 = head->back().q, q2 = tail->front().q;
  // the circle both free ends lie on: in C2 one per connection path (cylinder), in C1 one for both
  const int paths = problem.model.connection_paths(s.sheet);
  int landmark = 0;
  std::optional<Circle> c1, c2;
  for (int j = 0; j < (paths >= 2 && problem.model.manifold_count(s.sheet) == 2 ? 2 : 1); ++j) {
    auto a = circle_at(problem, s.sheet, j, t_a);
    auto b = circle_at(problem, s.sheet, j, t_b);
    if (!a || !b) return std::nullopt;
    if (a->path->project(q1).distance < 1e-5 && b->path->project(q2).distance < 1e-5) {
      landmark = j;
      c1 = std::move(a);
      c2 = std::move(b);
      break;
    }
  }
  if (!c1) return std::nullopt;  // the ends lie on different cylinders
  const bool two_landmarks = c1->psi_other >= 0 && c2->psi_other >= 0;
  const double th1 = c1->theta(q1);
  const double th2_base = c2->theta(q2);
  // whole turns m so that the sweep from th1 to th2 + 2 pi m makes the class's crossings
  const std::optional<double> th2 = swept_theta(th1, th2_base, crossings, landmark, two_landmarks);
  if (!th2) return std::nullopt;
  const int n = std::max(2, static_cast<int>(std::ceil(std::abs(*th2 - th1) / (kPi / 6))));
  instant::BidirectionalOptions bo;
  bo.criterion = problem.criterion;
  instant::BidirectionalPlanner planner(problem.chain, problem.task, bo);
  Samples out = *head;
  JointVector q = q1;
  double t = t_a;
  for (int j = 1; j <= n; ++j) {
    const double tj = t_a + (t_b - t_a) * j / n;
    JointVector target;
    if (j == n) {
      target = lift_near(q2, q, problem.angles());
    } else {
      const double th = th1 + (*th2 - th1) * j / n;
      const auto c = circle_at(problem, s.sheet, landmark, tj);
      if (!c) return std::nullopt;
      target = lift_near(c->at(th), q, problem.angles());
    }
    const auto r = planner.connect(t, q, tj, target);
    if (!r.met) return std::nullopt;
    append(out, r.samples);
    q = r.samples.back().q;
    t = tj;
  }
  lift_path_near(*tail, q, problem.angles());
  append(out, *tail);
  return out;
}

}  // namespace

std::optional<Samples> sweep_subtask(GlobalProblem& problem, int k, const JointVector& qa, const JointVector& qb,
                                     const std::array<int, 2>& crossings, double end_fraction) {
  GlobalProblem::SweepKey key{k, crossings, {std::bit_cast<std::uint64_t>(end_fraction)}};
  if (problem.keep_sweeps) {
    for (const double v : qa) key.bits.push_back(std::bit_cast<std::uint64_t>(v));
    for (const double v : qb) key.bits.push_back(std::bit_cast<std::uint64_t>(v));
    if (const auto* kept = problem.kept_sweep(key)) return *kept;
  }
  auto path = plan_sweep(problem, k, qa, qb, crossings, end_fraction);
  // the sweeps planned, not those that failed: a failure may be the solve's termination cutting a
  // free path short (telling which would poll the condition, and after_polls counts the polls)
  if (path && problem.keep_sweeps) problem.keep_sweep(std::move(key), *path);
  return path;
}

std::vector<SubtaskClassData> seed_subtask(GlobalProblem& problem, int k, const SubtaskSearchOptions& options,
                                           SubtaskSearchStats& stats) {
  const auto start_time = Clock::now();
  const auto& s = problem.subtask(k);
  const auto& start_nodes = problem.roadmap.node_paths[static_cast<size_t>(k)];
  const auto& end_nodes = problem.roadmap.node_paths[static_cast<size_t>(k + 1)];
  std::vector<SubtaskClassData> classes;
  auto keep = [&](const Samples& path) -> const SubtaskClassData* {
    const auto c = problem.classify(k, path);
    const auto edge = problem.edge_of(k, c);
    if (!edge) {
      ++stats.cycles;
      return nullptr;
    }
    auto it = std::find_if(classes.begin(), classes.end(), [&](const auto& d) { return d.key == c; });
    if (it == classes.end()) {
      classes.push_back({c, *edge, {}, {}});
      it = classes.end() - 1;
    }
    if (static_cast<int>(it->seeds.size()) < options.seeds_per_class) {
      it->seeds.push_back(path);
      ++stats.seeds;
    }
    return &*it;
  };
  const bool free_start = s.start_condition < 0 && !s.fixed_start, free_end = s.end_condition < 0 && !s.fixed_end;
  // the samples of an end: its node's, or the fixed configuration
  auto samples = [&](int end, const selfmotion::SelfMotionPath& node) {
    if (const JointVector* q = problem.fixed_end(k, end)) return std::vector<JointVector>{*q};
    return node_samples(node, options.samples_per_node, options.bound_offset);
  };
  if (free_start || free_end) {
    // seeded from the samples of the constrained end (or the start of a whole task)
    const bool forward = free_end;
    const auto& nodes = forward ? start_nodes : end_nodes;
    for (const auto& node : nodes)
      for (const auto& q : samples(forward ? 0 : 1, node)) {
        ++stats.attempts;
        const auto path = forward ? free_path(problem, s.t0, q, s.t1) : free_path(problem, s.t1, q, s.t0);
        if (path) keep(*path);
      }
  } else {
    // every roadmap edge between each pair of nodes, by a sweep in its class
    const auto& g = problem.roadmap.graph->graph();
    for (int a = 0; a < static_cast<int>(start_nodes.size()); ++a) {
      const auto qa_list = samples(0, start_nodes[static_cast<size_t>(a)]);
      for (const auto e : boost::make_iterator_range(boost::out_edges(problem.roadmap.graph->vertex(k, a), g))) {
        const int b = g[boost::target(e, g)].branch;
        const auto qb_list = samples(1, end_nodes[static_cast<size_t>(b)]);
        int found = 0;
        for (const auto& qa : qa_list)
          for (const auto& qb : qb_list) {
            if (found >= options.seeds_per_class) break;
            ++stats.attempts;
            const auto path = sweep_subtask(problem, k, qa, qb, g[e].crossings);
            if (!path) continue;
            const auto* d = keep(*path);
            if (d && d->edge == e) ++found;
          }
      }
    }
  }
  stats.seed_seconds += seconds_since(start_time);
  return classes;
}

void deform_subtask(GlobalProblem& problem, int k, std::vector<SubtaskClassData>& classes,
                    const SubtaskSearchOptions& options, const deform::DeformOptions& deform, SubtaskSearchStats& stats) {
  const auto start_time = Clock::now();
  const auto& s = problem.subtask(k);
  const double dt = s.t1 - s.t0;
  const auto window = problem.task.window(s.t0, s.t1);
  deform::DeformOptions d = deform;
  d.boundary = problem.boundary_of(k, k);  // free, but a fixed task end stays
  d.nodes = options.nodes;
  d.required_times.clear();
  // Step 3's optima are the certificate's bounds: their rounds converge before a re-centring, as
  // Sec. 3.6 has it (stopping at +-s early reaches other local optima in a few classes: ch3_task1_fixed
  // 2 promising classes -> 1, three of six random tasks' promising counts moved; session 25)
  d.recentre_within = 0.0;
  // node_pieces: an atlas at the uniform node times (the window's, as deform_path computes them),
  // seeded with every class's seeds there in class order; a node it cannot serve is traced
  std::optional<selfmotion::SelfMotionAtlas> atlas;
  if (options.node_pieces && d.node_times.empty()) {
    selfmotion::TraceOptions o;
    o.criterion = d.criterion;
    atlas.emplace(problem.chain, window.space(), o);
    for (int i = 0; i < d.nodes; ++i) {
      const double tw = static_cast<double>(i) / (d.nodes - 1);
      std::vector<JointVector> seeds;
      for (const auto& c : classes)
        for (const auto& sd : c.seeds) seeds.push_back(instant::interpolate(sd, s.t0 + tw * dt));
      TaskVector x;
      window.evaluate(tw, x);
      atlas->add_point(x, seeds);
    }
    d.atlas = &*atlas;
    d.atlas_whole = false;
  }
  auto deform_seed = [&](SubtaskClassData& c, const Samples& seed) {
    ++stats.deformations;
    const deform::DeformOutcome r = deform::deform_path(problem.chain, window, to_window(seed, s.t0, s.t1), d, problem.stop);
    if (!r.converged) {
      ++stats.not_converged;
      return;
    }
    Samples path = from_window(r.path, s.t0, s.t1);
    const double cost = r.cost / dt;  // (3.2) over [t0, t1] from the window's time
    const bool in_class = problem.classify(k, path) == c.key;
    if (!r.stayed_in_class || !in_class) {
      ++stats.left_class;
      c.left = true;
      if (in_class && r.at_singularity) {  // converged on the class's boundary: a local minimum of its closure
        ++stats.at_boundary;
        c.closure_bound = std::min(c.closure_bound, cost);
      }
      return;
    }
    bool duplicate = false;
    for (auto& o : c.optima)
      if (std::abs(o.cost - cost) <= options.optimum_tolerance * std::max(1.0, cost) ||
          path_distance(o.path, path, s.t0, s.t1, problem.angles()) < options.optimum_distance) {
        duplicate = true;
        if (cost < o.cost) o = {std::move(path), cost};
        break;
      }
    if (!duplicate) c.optima.push_back({std::move(path), cost});
  };
  // pass 1: the first seed of every class; pass 2: the other seeds of the classes whose optimum is
  // within extra_seed_factor of the sub-task's cheapest (a class far above it cannot matter)
  for (auto& c : classes)
    if (!c.seeds.empty()) deform_seed(c, c.seeds.front());
  double cheapest = std::numeric_limits<double>::infinity();
  for (const auto& c : classes)
    if (!c.optima.empty()) cheapest = std::min(cheapest, c.optima.front().cost);
  for (auto& c : classes) {
    if (!c.optima.empty() && c.optima.front().cost > options.extra_seed_factor * cheapest) continue;
    for (size_t i = 1; i < c.seeds.size(); ++i) deform_seed(c, c.seeds[i]);
  }
  for (auto& c : classes)
    std::sort(c.optima.begin(), c.optima.end(), [](const auto& a, const auto& b) { return a.cost < b.cost; });
  stats.deform_seconds += seconds_since(start_time);
}

}  // namespace bb::global
