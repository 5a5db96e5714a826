#include "global/window_bounds.hpp"

#include <algorithm>
#include <array>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <chrono>
#include <cmath>
#include <optional>

namespace bb::global {

WindowBounds::WindowBounds(GlobalProblem& problem, RouteJoiner& joiner, int window, const deform::DeformOptions& complete,
                           std::function<double(const RoadmapEdge&)> single, double fraction, double margin,
                           const deform::DeformOptions* dense, int threads)
    : p_(problem), joiner_(joiner), window_(window), base_(complete), dense_(dense ? *dense : deform::DeformOptions{}),
      single_(std::move(single)), fraction_(fraction), margin_(margin), threads_(std::max(1, threads)) {
  if (window_ < 2) throw InvalidInput("bb.bound_window: window bounds need at least 2 sub-tasks");
  if (base_.node_times.size() < 2) throw InvalidInput("bb: internal: window bounds need the complete deformation's node times");
  if (!(margin_ >= 0.0 && margin_ < 1.0)) throw InvalidInput("bb.optimum_tolerance: expected a number in [0, 1)");
  base_.boundary = deform::PathBoundary::kFree;
  base_.required_times.clear();
  dense_.boundary = deform::PathBoundary::kFree;
  dense_.required_times.clear();
}

double WindowBounds::singles(const std::vector<RoadmapEdge>& edges) const {
  double sum = 0.0;
  for (const auto& e : edges) sum += single_(e);
  return sum;
}

void WindowBounds::commit(Window& w) {
  if (w.committed) return;
  w.committed = true;
  ++committed_;
  failed_ += w.optimum ? 0 : 1;
  lowered_by_least_travel_ += w.lowered_by_least_travel ? 1 : 0;
}

void WindowBounds::forget_uncommitted() {
  std::erase_if(memo_, [](const auto& entry) { return !entry.second.committed; });
}

const WindowBounds::Window* WindowBounds::committed_window(const std::vector<RoadmapEdge>& route, int k0, int len) const {
  if (k0 < 0 || len < 2 || k0 + len > static_cast<int>(route.size())) return nullptr;
  const auto it = memo_.find({k0, std::vector<RoadmapEdge>(route.begin() + k0, route.begin() + k0 + len)});
  return it == memo_.end() || !it->second.committed ? nullptr : &it->second;
}

std::optional<double> WindowBounds::computed_optimum(const std::vector<RoadmapEdge>& route, int k0, int len) const {
  const Window* w = committed_window(route, k0, len);
  return w ? w->optimum : std::nullopt;
}

std::optional<double> WindowBounds::computed_bound(const std::vector<RoadmapEdge>& route, int k0, int len) {
  const Window* w = committed_window(route, k0, len);
  if (!w) return std::nullopt;
  return bound_of(k0, std::vector<RoadmapEdge>(route.begin() + k0, route.begin() + k0 + len), w->optimum, true);
}

bool WindowBounds::repair(const std::vector<RoadmapEdge>& route, int k0, int len, double cost, const Samples* seed, bool* deepened) {
  if (deepened) *deepened = false;
  if (!committed_window(route, k0, len)) return false;
  const std::vector<RoadmapEdge> edges(route.begin() + k0, route.begin() + k0 + len);
  Window* w = &memo_.find({k0, edges})->second;
  if (!w->optimum) return false;
  const double before = *w->optimum;
  double lowered = std::min(before, cost);
  if (seed)
    if (const auto piece = p_.piece_on_task(*seed, p_.subtask(k0).t0, p_.subtask(k0 + len - 1).t1))
      if (const auto c = deform_window(k0, edges, *piece); c && *c < lowered) {
        lowered = *c;
        if (deepened) *deepened = true;
      }
  w->optimum = lowered;
  return lowered < before;
}

double WindowBounds::bound_of(int k0, const std::vector<RoadmapEdge>& edges, const std::optional<double>& optimum, bool commit) {
  double value = singles(edges);
  if (optimum) return std::max(value, (1.0 - margin_) * *optimum);
  // no window optimum: the best split of the window into two shorter windows stands
  for (size_t split = 1; split < edges.size(); ++split) {
    const std::vector<RoadmapEdge> a(edges.begin(), edges.begin() + split), b(edges.begin() + split, edges.end());
    value = std::max(value, piece(k0, a, commit) + piece(k0 + static_cast<int>(split), b, commit));
  }
  return value;
}

double WindowBounds::partition_bound(const std::vector<RoadmapEdge>& route, int offset, double cutoff, bool commit, bool known) {
  const int K = static_cast<int>(route.size());
  double sum = singles(route);
  for (int k = 0; k < K && sum < cutoff;) {
    const int len = std::min(k == 0 && offset > 0 ? offset : window_, K - k);
    const std::vector<RoadmapEdge> edges(route.begin() + k, route.begin() + k + len);
    if (!known) {
      sum += piece(k, edges, commit) - singles(edges);
    } else if (const Window* w = committed_window(route, k, len); w && w->optimum) {
      sum += bound_of(k, edges, w->optimum, commit) - singles(edges);
    }
    k += len;
  }
  return sum;
}

double WindowBounds::route_bound(const std::vector<RoadmapEdge>& route, double cutoff, bool commit) {
  const int K = static_cast<int>(route.size());
  double best = singles(route);
  if (K < 2) return best;
  const int offsets = std::min(window_, K);
  // first by the windows committed alone: a partition they take to the cutoff culls the route
  // without a deformation
  std::vector<std::pair<double, int>> known;
  for (int offset = 0; offset < offsets && std::isfinite(cutoff); ++offset) {
    const double sum = partition_bound(route, offset, cutoff, commit, /*known=*/true);
    if (sum >= cutoff) return sum;
    known.emplace_back(sum, offset);
  }
  if (known.empty())
    for (int offset = 0; offset < offsets; ++offset) known.emplace_back(0.0, offset);
  // then with the windows computed, the partitions the known windows bound highest first (the
  // likeliest to reach the cutoff with the fewest deformations)
  std::stable_sort(known.begin(), known.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [sum, offset] : known) {
    best = std::max(best, partition_bound(route, offset, cutoff, commit, /*known=*/false));
    if (best >= cutoff) break;
  }
  return best;
}

double WindowBounds::piece(int k0, const std::vector<RoadmapEdge>& edges, bool commit) {
  if (edges.size() == 1) return single_(edges.front());
  auto key = std::make_pair(k0, edges);
  if (const auto it = memo_.find(key); it != memo_.end()) {
    if (commit) this->commit(it->second);
    return bound_of(k0, edges, it->second.optimum, commit);
  }
  const auto t_start = std::chrono::steady_clock::now();
  ++depth_;  // the fallback below recurses; only the outermost call counts time
  // the smallest optimum from five initial paths: the joined one, the swept one, a sweep to the
  // ends of the Step 2 seeds, the seeds chained, the least-travel chain (a seed equal to an earlier
  // one is not deformed again). All of them, since the classes of a window admit paths that differ
  // by a whole turn of a joint, whose deformations do not undo it: on the four-crossing task the
  // swept seed of sub-tasks 2-4 in 2a[0,1] 3a 4a turns q3 by -6.27 and deforms to 7.99, the sweep to
  // the seeds' ends turns it by -4.06 and deforms to 2.09 (q3 -1.41), the classes' minimum (session
  // 17; before, the last two were tried only when the first two failed); on ch3_general's window of
  // sub-tasks 2-4 in 2a[0,1] 3b 4a the first four all deform to 23.75 and the least-travel chain
  // (session 18) to 5.137, the minimum a witness's repair found there
  const int n = static_cast<int>(edges.size());
  const double t0 = p_.subtask(k0).t0, t1 = p_.subtask(k0 + n - 1).t1;
  // Built on this thread (the joiner and the problem's tracer are not thread-safe), each initial
  // path is deformed as soon as it is built, on the other threads (deform_path uses the problem's
  // chain and task only), and on this one once all are built: building overlaps deforming. The
  // outcomes are kept by index and judged in order, so the bound is the same at any thread count.
  constexpr int kVariants = 5;
  std::array<Samples, kVariants> seeds;
  std::array<int, kVariants> variants{};
  std::array<deform::DeformOutcome, kVariants> outcomes;
  std::array<std::exception_ptr, kVariants> failures;  // the first by index is rethrown, as one thread would
  int built = 0, taken = 0;
  bool building = true;
  std::mutex mutex;
  std::condition_variable ready;
  const auto window = p_.task.window(t0, t1);
  const deform::DeformOptions d = window_options(k0, n, base_);
  auto work = [&] {
    for (;;) {
      int i = 0;
      {
        std::unique_lock lock(mutex);
        ready.wait(lock, [&] { return taken < built || !building; });
        if (taken >= built) return;  // every initial path built and taken
        i = taken++;
      }
      try {  // exception boundary: rethrown by the calling thread
        outcomes[static_cast<size_t>(i)] = deform::deform_path(p_.chain, window, to_window(seeds[static_cast<size_t>(i)], t0, t1), d, p_.stop);
      } catch (...) {  // exception boundary
        failures[static_cast<size_t>(i)] = std::current_exception();
      }
    }
  };
  auto finish_building = [&] {
    {
      const std::lock_guard lock(mutex);
      building = false;
    }
    ready.notify_all();
  };
  std::exception_ptr build_failure;
  {
    std::vector<std::jthread> pool;
    struct Finish {  // destroyed before the pool joins: no worker waits for a path that never comes
      decltype(finish_building)& f;
      ~Finish() { f(); }
    } finish{finish_building};
    for (int i = 1; i < std::min(threads_, kVariants); ++i) pool.emplace_back(work);
    try {  // exception boundary: the workers are joined first
      for (int variant = 0; variant < kVariants; ++variant) {
        auto seed = variant == 0   ? joiner_.join_range(edges, k0, fraction_)
                    : variant == 3 ? joiner_.seed_chain(edges, k0, false)
                    : variant == 4 ? joiner_.least_travel_range(edges, k0)
                                   : joiner_.sweep_range(edges, k0, variant == 2);
        if (!seed) continue;
        // a seed equal to an earlier one is not deformed again (the earlier ones are only read)
        if (std::any_of(seeds.begin(), seeds.begin() + built,
                        [&](const Samples& x) { return path_distance(x, *seed, t0, t1, p_.angles()) < 1e-9; }))
          continue;
        if (built == 0 && on_window) on_window(k0, k0 + n - 1, d.nodes);
        {
          const std::lock_guard lock(mutex);
          seeds[static_cast<size_t>(built)] = std::move(*seed);
          variants[static_cast<size_t>(built)] = variant;
          ++built;
        }
        ready.notify_one();
      }
    } catch (...) {  // exception boundary
      build_failure = std::current_exception();
    }
    finish_building();
    if (!build_failure) work();
  }
  if (build_failure) std::rethrow_exception(build_failure);
  for (const auto& f : failures)
    if (f) std::rethrow_exception(f);
  Window w;
  for (size_t i = 0; i < static_cast<size_t>(built); ++i)
    if (const auto c = judge(k0, edges, seeds[i], outcomes[i])) {
      if (variants[i] == 4 && (!w.optimum || *c < (1.0 - 1e-6) * *w.optimum)) w.lowered_by_least_travel = true;
      w.optimum = std::min(w.optimum.value_or(*c), *c);
    }
  if (commit) this->commit(w);
  const double value = bound_of(k0, edges, w.optimum, commit);
  memo_.emplace(std::move(key), w);
  if (--depth_ == 0) seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return value;
}

// The options of a window deformation with free ends (a fixed task end stays) on
// task.window(t0, t1), at the complete deformation's node times inside the window (so the window of
// a complete path on those nodes is a feasible point: the window optimum is below it up to the
// refinements either makes).
deform::DeformOptions WindowBounds::window_options(int k0, int n, const deform::DeformOptions& base) const {
  const double t0 = p_.subtask(k0).t0, t1 = p_.subtask(k0 + n - 1).t1;
  deform::DeformOptions d = base;
  d.boundary = p_.boundary_of(k0, k0 + n - 1);  // free, but a fixed task end stays
  d.node_times.clear();
  for (const double t : base.node_times)
    if (t >= t0 - 1e-12 && t <= t1 + 1e-12) d.node_times.push_back(std::clamp((t - t0) / (t1 - t0), 0.0, 1.0));
  d.node_times.front() = 0.0;
  d.node_times.back() = 1.0;
  d.nodes = static_cast<int>(d.node_times.size());
  return d;
}

// A deformation's verdict: its cost in task time when it converged in the window's classes, else
// nullopt; a slip out of them (not at the boundary) is deformed again from `seed` on denser nodes.
std::optional<double> WindowBounds::judge(int k0, const std::vector<RoadmapEdge>& edges, const Samples& seed,
                                          const deform::DeformOutcome& first) {
  const int n = static_cast<int>(edges.size());
  const double t0 = p_.subtask(k0).t0, t1 = p_.subtask(k0 + n - 1).t1;
  std::optional<deform::DeformOutcome> redeformed;
  for (const deform::DeformOptions* base : {&base_, &dense_}) {
    if (base->node_times.empty()) break;  // no denser nodes to slip back with
    if (base == &dense_) {
      const auto d = window_options(k0, n, dense_);
      if (on_window) on_window(k0, k0 + n - 1, d.nodes);
      redeformed = deform::deform_path(p_.chain, p_.task.window(t0, t1), to_window(seed, t0, t1), d, p_.stop);
    }
    const deform::DeformOutcome& r = redeformed ? *redeformed : first;
    if (!r.converged) return std::nullopt;
    const Samples path = from_window(r.path, t0, t1);
    bool in_classes = true;
    for (int j = 0; j < n && in_classes; ++j) {
      const auto e = p_.edge_of(k0 + j, p_.classify(k0 + j, path));
      in_classes = e && *e == edges[static_cast<size_t>(j)];
    }
    // in its classes: an interior optimum, or (a node on a singular configuration) a local minimum of
    // their closure, which bounds them as well; out of them without touching the boundary: a slip,
    // deformed again on denser nodes
    if (in_classes && (r.stayed_in_class || r.at_singularity)) return r.cost / (t1 - t0);
    if (!r.stayed_in_class) return std::nullopt;
  }
  return std::nullopt;
}

// The window optimum from one initial path (the repair's deepening), as piece() judges each of its own.
std::optional<double> WindowBounds::deform_window(int k0, const std::vector<RoadmapEdge>& edges, const Samples& seed) {
  const int n = static_cast<int>(edges.size());
  const double t0 = p_.subtask(k0).t0, t1 = p_.subtask(k0 + n - 1).t1;
  const auto d = window_options(k0, n, base_);
  if (on_window) on_window(k0, k0 + n - 1, d.nodes);
  return judge(k0, edges, seed, deform::deform_path(p_.chain, p_.task.window(t0, t1), to_window(seed, t0, t1), d, p_.stop));
}
}  // namespace bb::global
