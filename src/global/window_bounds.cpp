#include "global/window_bounds.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <optional>
#include <thread>

namespace bb::global {

// What a thread needs to compute windows: a problem (its tracer is not thread-safe), a joiner on
// it, and a memo (the shared one on the calling thread, a private copy on the others)
struct WindowBounds::Context {
  GlobalProblem& problem;
  RouteJoiner& joiner;
  Memo& memo;
};

WindowBounds::WindowBounds(GlobalProblem& problem, RouteJoiner& joiner, int window, const deform::DeformOptions& complete,
                           std::function<double(const RoadmapEdge&)> single, double fraction, double margin, int threads)
    : p_(problem), joiner_(joiner), window_(window), base_(complete),
      single_(std::move(single)), fraction_(fraction), margin_(margin), threads_(std::max(1, threads)) {
  if (window_ < 2) throw InvalidInput("bb.bound_window: window bounds need at least 2 sub-tasks");
  if (base_.node_times.size() < 2) throw InvalidInput("bb: internal: window bounds need the complete deformation's node times");
  if (!(margin_ >= 0.0 && margin_ < 1.0)) throw InvalidInput("bb.optimum_tolerance: expected a number in [0, 1)");
  base_.boundary = deform::PathBoundary::kFree;
  base_.required_times.clear();
}

long WindowBounds::failed() const {
  return static_cast<long>(std::count_if(memo_.begin(), memo_.end(), [](const auto& e) { return e.second.failed; }));
}

double WindowBounds::singles(const std::vector<RoadmapEdge>& edges) const {
  double sum = 0.0;
  for (const auto& e : edges) sum += single_(e);
  return sum;
}

double WindowBounds::route_bound(const std::vector<RoadmapEdge>& route, double cutoff) {
  const int K = static_cast<int>(route.size());
  const double thesis = singles(route);
  double best = thesis;
  Context main{p_, joiner_, memo_};
  for (int offset = 0; offset < std::min(window_, K) && K >= 2; ++offset) {
    // pieces [0, offset), then windows of window_ sub-tasks, the last one shorter
    std::vector<Key> pieces;
    for (int k = 0; k < K;) {
      const int len = std::min(k == 0 && offset > 0 ? offset : window_, K - k);
      pieces.emplace_back(k, std::vector<RoadmapEdge>(route.begin() + k, route.begin() + k + len));
      k += len;
    }
    compute(pieces);  // every window of the partition, in parallel
    // the running sum starts at the thesis bound and each piece replaces its singles by its window bound
    double sum = thesis;
    for (size_t i = 0; i < pieces.size() && sum < cutoff; ++i)
      sum += piece(main, pieces[i].first, pieces[i].second) - singles(pieces[i].second);
    best = std::max(best, sum);
    if (best >= cutoff) break;
  }
  return best;
}

void WindowBounds::compute(const std::vector<Key>& windows) {
  std::vector<const Key*> todo;
  for (const auto& w : windows)
    if (w.second.size() >= 2 && !memo_.count(w)) todo.push_back(&w);
  if (todo.empty()) return;
  const auto t_start = std::chrono::steady_clock::now();
  const int threads = std::min(threads_, static_cast<int>(todo.size()));
  if (threads <= 1) {
    Context main{p_, joiner_, memo_};
    for (const Key* w : todo) piece(main, w->first, w->second);
  } else {
    // each thread: its own problem and joiner, a copy of the memo; their new windows are merged
    // afterwards (a window's value depends on the window alone, so copies computed twice agree)
    std::vector<Memo> memos(static_cast<size_t>(threads), memo_);
    std::atomic<size_t> next{0};
    std::exception_ptr failure;
    std::mutex failure_mutex;
    auto work = [&](int t) {
      try {  // exception boundary: a thread's exception is rethrown by the calling thread
        GlobalProblem problem(p_.chain, p_.task, p_.model, p_.roadmap, p_.criterion);
        problem.stop = p_.stop;
        RouteJoiner joiner(problem, joiner_.classes());
        Context cx{problem, joiner, memos[static_cast<size_t>(t)]};
        for (size_t i = next++; i < todo.size(); i = next++) piece(cx, todo[i]->first, todo[i]->second);
      } catch (...) {  // exception boundary
        const std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    };
    {
      std::vector<std::jthread> pool;
      for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
      work(0);
    }
    if (failure) std::rethrow_exception(failure);
    for (auto& m : memos) memo_.merge(m);  // keys already in memo_ stay in m
  }
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
}

double WindowBounds::piece(Context& cx, int k0, const std::vector<RoadmapEdge>& edges) {
  if (edges.size() == 1) return single_(edges.front());
  Key key(k0, edges);
  if (const auto it = cx.memo.find(key); it != cx.memo.end()) return it->second.value;
  std::optional<double> bound;
  // the joined and the swept initial path; when neither converges in the classes, a sweep to the
  // ends of the Step 2 seeds
  for (int variant = 0; variant < 3 && !(variant == 2 && bound); ++variant) {
    const auto seed = variant == 0 ? cx.joiner.join_range(edges, k0, fraction_) : cx.joiner.sweep_range(edges, k0, variant == 2);
    if (!seed) continue;
    if (const auto c = deform_window(cx, k0, edges, *seed)) bound = std::min(bound.value_or(*c), *c);
  }
  Entry entry{singles(edges), !bound};
  if (bound) {
    entry.value = std::max(entry.value, (1.0 - margin_) * *bound);
  } else {  // no window optimum: the best split of the window into two shorter windows stands
    for (size_t split = 1; split < edges.size(); ++split) {
      const std::vector<RoadmapEdge> a(edges.begin(), edges.begin() + split), b(edges.begin() + split, edges.end());
      entry.value = std::max(entry.value, piece(cx, k0, a) + piece(cx, k0 + static_cast<int>(split), b));
    }
  }
  cx.memo.emplace(std::move(key), entry);
  return entry.value;
}

// The window optimum with free ends (a fixed task end stays) on task.window(t0, t1), at the complete deformation's node
// times inside the window (so the window of a complete path on those nodes is a feasible point:
// the window optimum is below it up to the refinements either makes); its cost in task time, or
// nullopt when the deformation does not converge in the window's classes.
std::optional<double> WindowBounds::deform_window(Context& cx, int k0, const std::vector<RoadmapEdge>& edges,
                                                  const Samples& seed) {
  GlobalProblem& p = cx.problem;
  const int n = static_cast<int>(edges.size());
  const double t0 = p.subtask(k0).t0, t1 = p.subtask(k0 + n - 1).t1;
  deform::DeformOptions d = base_;
  d.boundary = p.boundary_of(k0, k0 + n - 1);  // free, but a fixed task end stays
  d.node_times.clear();
  for (const double t : base_.node_times)
    if (t >= t0 - 1e-12 && t <= t1 + 1e-12) d.node_times.push_back(std::clamp((t - t0) / (t1 - t0), 0.0, 1.0));
  d.node_times.front() = 0.0;
  d.node_times.back() = 1.0;
  d.nodes = static_cast<int>(d.node_times.size());
  if (on_window) on_window(k0, k0 + n - 1, d.nodes);
  const auto r = deform::deform_path(p.chain, p.task.window(t0, t1), to_window(seed, t0, t1), d, p.stop);
  if (!r.converged || !r.stayed_in_class) return std::nullopt;
  const Samples path = from_window(r.path, t0, t1);
  for (int j = 0; j < n; ++j) {
    const auto e = p.edge_of(k0 + j, p.classify(k0 + j, path));
    if (!e || *e != edges[static_cast<size_t>(j)]) return std::nullopt;
  }
  return r.cost / (t1 - t0);
}

}  // namespace bb::global
