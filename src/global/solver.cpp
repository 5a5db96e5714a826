#include "global/solver.hpp"

#include "core/stopwatch.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <future>
#include <memory>
#include <functional>
#include <optional>
#include <atomic>
#include <exception>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "arms/arm_factory.hpp"
#include "global/dynamic_programming.hpp"
#include "global/route_joiner.hpp"
#include "global/rikc_step_cost.hpp"
#include "global/route_search.hpp"
#include "global/window_bounds.hpp"
#include "instant/sample_interpolation.hpp"
#include "selfmotion/self_motion_atlas.hpp"

namespace bb::global {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// One solve: the state its steps share, each step a member function.
class Solve {
 public:
  Solve(const rikc::Problem& problem, const roadmap::BifurcationModel& model, const SolveOptions& options,
        const RunControl& control)
      : problem_in_(problem), chain_(problem.chain()), task_in_(problem.task()), model_(model), options_(options), control_(control),
        stop_(control.stop.within(options.time_budget)), bt_(boundary_task(problem, model, options)),
        periodic_(problem.boundary() == rikc::PathBoundary::kPeriodic) {
    out_.time_shift = bt_.shift;
  }

  SolveResult run() {
    start_dp_priming();
    if (step1_roadmap() && steps2_3_subtask_bounds()) {
      step5_prepare();
      step5_prime_upper_bound();
      step5_search_and_repair();
    }
    certify();
    return std::move(out_);
  }

 private:
  struct ClassOutcome {  // of a class searched in Step 5
    bool searched = false;                     // a deformation converged in the class
    bool left = false, not_converged = false;  // why not, if not
    double closure = kInf;                     // the cheapest local minimum on the class's boundary
  };

  // Step 5's look-ahead: the first initial path of a class, built and deformed before the class is
  // committed (search_class then takes the outcome instead of deforming it again)
  struct FirstAttempt {
    std::optional<Samples> initial;
    bool exists = true;  // (initial_path's)
    double join_seconds = 0.0;
    std::future<std::pair<deform::DeformOutcome, double>> outcome;  // with its seconds; none without an initial path
  };
  struct Ahead {  // a route taken from the queue ahead of its commit
    std::vector<RoadmapEdge> route;
    double lower_bound = 0.0;            // its sub-task bound
    std::unique_ptr<FirstAttempt> first;  // none: culled ahead, or searched in an earlier round
  };

  const rikc::TaskManipulationPath& task() const { return bt_.task; }
  int subtasks() const { return problem_->subtasks(); }
  void report(const char* stage, const std::string& detail, double done = 0.0,
              double total = std::numeric_limits<double>::quiet_NaN()) const {
    control_.report({"solve", stage, detail, done, total, seconds_since(t_start_)});
  }
  bool stopped(const char* where) {
    if (!stop_.should_stop()) return false;
    out_.stop = SolveStop::kTerminated;
    if (out_.terminated_in.empty()) out_.terminated_in = where;
    return true;
  }

  // Step 1, on the task shifted onto a coregular value for periodic ends
  bool step1_roadmap() {
    roadmap_ = roadmap::build_roadmap(chain_, task(), model_, bt_.roadmap, stop_);
    out_.seconds.roadmap = seconds_since(t_start_);
    if (!roadmap_.complete) {  // the termination condition stopped Step 1
      out_.stop = SolveStop::kTerminated;
      out_.terminated_in = "step 1";
      return false;
    }
    out_.homotopy_classes = roadmap_.graph->count_classes_by_formula();
    out_.homotopy_classes_traversal = roadmap_.graph->count_classes_by_traversal();
    problem_.emplace(chain_, task(), model_, roadmap_, options_.deform.criterion);
    problem_->stop = stop_;
    report("step 1", std::to_string(subtasks()) + " sub-tasks, " + std::to_string(out_.homotopy_classes) + " homotopy classes");
    return true;
  }

  // bb.threads (0: every core)
  [[nodiscard]] int thread_count() const {
    return options_.threads > 0 ? options_.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  }

  // Steps 2 and 3: seeds of every sub-task class and their free-end optima, the sub-task bounds.
  // The sub-tasks are independent: threads take them in turn, each with its own GlobalProblem (its
  // tracer is not thread-safe), and the results are collected by sub-task, so that they are the
  // same at any thread count.
  bool steps2_3_subtask_bounds() {
    const int K = subtasks();
    classes_.assign(static_cast<size_t>(K), {});
    std::vector<SubtaskSearchStats> stats(static_cast<size_t>(K));
    std::vector<char> done(static_cast<size_t>(K), 0);
    std::atomic<int> next{0};
    std::mutex report_mutex;
    int reported = 0;
    std::exception_ptr failure;
    auto work = [&] {
      try {  // exception boundary: a thread's exception is rethrown by the solve's thread
      GlobalProblem local(chain_, task(), model_, roadmap_, options_.deform.criterion);
      local.stop = stop_;
      local.keep_sweeps = false;  // Step 2 asks for each sweep once
      for (int k = next++; k < K; k = next++) {
        if (stop_.should_stop() || failure) break;
        auto& classes = classes_[static_cast<size_t>(k)];
        auto& st = stats[static_cast<size_t>(k)];
        classes = seed_subtask(local, k, options_.subtask, st);
        deform_subtask(local, k, classes, options_.subtask, options_.deform, st);
        done[static_cast<size_t>(k)] = 1;
        const std::lock_guard lock(report_mutex);
        const auto r = subtask_report(k);
        report("steps 2-3", "sub-task " + r.label + ": " + std::to_string(r.seeded) + "/" + std::to_string(r.classes) +
                                " classes seeded, " + std::to_string(r.with_optimum) + " with an optimum",
               ++reported, K);
      }
      } catch (...) {  // exception boundary
        const std::lock_guard lock(report_mutex);
        if (!failure) failure = std::current_exception();
      }
    };
    const int threads = std::min(K, thread_count());
    {
      std::vector<std::jthread> pool;
      for (int i = 1; i < threads; ++i) pool.emplace_back(work);
      work();
    }
    if (failure) std::rethrow_exception(failure);
    for (int k = 0; k < K; ++k) {
      if (!done[static_cast<size_t>(k)]) {  // the termination condition stopped Steps 2-3 first
        stopped("steps 2-3");
        break;
      }
      out_.subtasks.push_back(subtask_report(k));
      const auto& st = stats[static_cast<size_t>(k)];
      auto& all = out_.subtask_stats;
      all.attempts += st.attempts, all.seeds += st.seeds, all.cycles += st.cycles, all.deformations += st.deformations;
      all.left_class += st.left_class, all.at_boundary += st.at_boundary, all.not_converged += st.not_converged;
      all.seed_seconds += st.seed_seconds, all.deform_seconds += st.deform_seconds;
    }
    if (stop_.should_stop()) stopped("steps 2-3");
    out_.seconds.seeds = out_.subtask_stats.seed_seconds;
    out_.seconds.subtask_deformation = out_.subtask_stats.deform_seconds;
    // the sub-task bound of a class: its cheapest optimum; for a class whose deformations all left
    // it (their infimum lies on its boundary, in the closure of another class of the sub-task) the
    // sub-task's cheapest optimum; else 0 (no bound keeps the certificate valid)
    cheapest_.assign(static_cast<size_t>(K), 0.0);
    for (int k = 0; k < K; ++k) {
      double m = kInf;
      for (const auto& c : classes_[static_cast<size_t>(k)])
        if (!c.optima.empty()) m = std::min(m, c.lower_bound());
      if (std::isfinite(m)) cheapest_[static_cast<size_t>(k)] = m;
    }
    return true;  // a stop in Steps 2-3 leaves valid (if weaker) bounds: Step 5 stops at once
  }

  SubtaskReport subtask_report(int k) const {
    const auto& placement = roadmap_.graph->subtasks()[static_cast<size_t>(k)];
    SubtaskReport r{placement.roadmap.label(), problem_->subtask(k).t0, problem_->subtask(k).t1,
                    static_cast<int>(placement.roadmap.edges.size()), 0, 0, 0, kInf};
    for (const auto& c : classes_[static_cast<size_t>(k)]) {
      ++r.seeded;
      if (!c.optima.empty()) ++r.with_optimum, r.best = std::min(r.best, c.optima.front().cost);
      r.optima += static_cast<int>(c.optima.size());
    }
    if (!std::isfinite(r.best)) r.best = 0.0;
    return r;
  }

  double weight(const RoadmapEdge& e) const {
    const double w = step3_weight(e);
    const auto it = repaired_.find(e);
    return it == repaired_.end() ? w : std::min(w, it->second);
  }
  double step3_weight(const RoadmapEdge& e) const {
    const int k = roadmap_.graph->graph()[e].subtask;
    for (const auto& c : classes_[static_cast<size_t>(k)])
      if (c.edge == e) {
        if (!c.optima.empty()) return c.lower_bound();
        if (!c.left) return 0.0;
        // every deformation left the class: its infimum lies on its boundary, so at or above the
        // sub-task's cheapest optimum, and at or above its closure's local minimum when one was found
        const double cheapest = cheapest_[static_cast<size_t>(k)];
        return std::isfinite(c.closure_bound) ? std::max(cheapest, c.closure_bound) : cheapest;
      }
    return 0.0;
  }
  std::function<double(const RoadmapEdge&)> weight_function() const {
    return [this](const RoadmapEdge& e) { return weight(e); };
  }

  void step5_prepare() {
    queue_.emplace(*roadmap_.graph, weight_function());
    joiner_.emplace(*problem_, classes_);
    complete_ = complete_deform_options(options_.deform, roadmap_, options_.complete_nodes_per_subtask);
    dense_ = complete_deform_options(options_.deform, roadmap_, 2 * options_.complete_nodes_per_subtask);
    if (options_.whole_node_paths) build_atlas();
    if (options_.bound_window >= 2 && subtasks() >= 2) {
      windows_.emplace(*problem_, *joiner_, options_.bound_window, complete_, weight_function(), options_.join_fraction,
                       options_.optimum_tolerance, options_.redeform_slips ? &dense_ : nullptr, thread_count());
      // a window's start, when no Step 5 line came for progress_interval (windows take ~0.1 s each)
      windows_->on_window = [this](int k0, int k1, int nodes) {
        if (seconds_since(last_step5_report_) < options_.progress_interval) return;
        step5_report("step 5: window bound", "deforming sub-tasks " + std::to_string(k0 + 1) + "-" + std::to_string(k1 + 1) +
                                                  " (" + std::to_string(nodes) + " nodes)");
      };
    }
  }

  // bb.whole_node_paths: the atlas's points are the complete node times, the midpoints between them
  // and the dense node times; its seeds at each the configurations of every sub-task optimum and
  // Step 2 seed over it, in the order of the classes (the components they lie on are traced from
  // the first; a node elsewhere is traced +-s)
  void build_atlas() {
    selfmotion::TraceOptions o;
    o.criterion = options_.deform.criterion;
    atlas_.emplace(chain_, task().space(), o);
    const int K = subtasks();
    // the points: the complete node times, the midpoints between them (a refinement's) and the dense
    // ones (a slip's deformation on twice the nodes per sub-task)
    std::vector<double> times = dense_.node_times;
    const auto& complete = complete_.node_times;
    for (size_t i = 0; i < complete.size(); ++i) {
      times.push_back(complete[i]);
      if (i + 1 < complete.size()) times.push_back(0.5 * (complete[i] + complete[i + 1]));
    }
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end(), [](double a, double b) { return b - a < 1e-12; }), times.end());
    for (const double t : times) {
      std::vector<JointVector> seeds;
      for (int k = 0; k < K; ++k) {
        if (t < problem_->subtask(k).t0 - 1e-12 || t > problem_->subtask(k).t1 + 1e-12) continue;
        for (const auto& c : classes_[static_cast<size_t>(k)]) {
          for (const auto& optimum : c.optima) seeds.push_back(instant::interpolate(optimum.path, t));
          for (const auto& sd : c.seeds) seeds.push_back(instant::interpolate(sd, t));
        }
      }
      TaskVector x;
      task().evaluate(t, x);
      atlas_->add_point(x, seeds);
    }
    complete_.atlas = &*atlas_;
    dense_.atlas = &*atlas_;
  }

  void step5_report(const char* stage, const std::string& detail) {
    last_step5_report_ = Clock::now();
    report(stage, detail);
  }

  bool known_optimum(const std::vector<LocalOptimum>& optima, const std::string& route, double cost) const {
    return std::any_of(optima.begin(), optima.end(), [&](const LocalOptimum& o) {
      return o.route == route && std::abs(o.cost - cost) <= options_.optimum_tolerance * std::max(1.0, cost);
    });
  }
  // a local optimum found again (within optimum_tolerance): keep the cheaper of the two paths
  void refine_known_optimum(std::vector<LocalOptimum>& optima, const std::string& route, const deform::DeformOutcome& r) {
    for (auto& o : optima)
      if (o.route == route && std::abs(o.cost - r.cost) <= options_.optimum_tolerance * std::max(1.0, r.cost) && r.cost < o.cost) {
        o.cost = r.cost;
        o.path = r.path;
        take_if_best(o);
      }
  }
  void take_if_best(const LocalOptimum& o) {
    if (o.cost < out_.best_cost) out_.best_cost = o.cost, out_.best_path = o.path, out_.best_route = o.route;
  }

  // the instantaneous path from start i of the priming: equally spaced on the start nodes, from a
  // fixed start (one path), backward from a fixed end, or the bi-directional join of both fixed ends
  std::optional<Samples> priming_path(int i) {
    const int K = subtasks();
    const JointVector* q0 = problem_->fixed_end(0, 0);
    const JointVector* qf = problem_->fixed_end(K - 1, 1);
    if (q0 || qf) {
      if (i > 0) return std::nullopt;
      if (!qf) return free_path(*problem_, 0.0, *q0, 1.0);
      if (!q0) return free_path(*problem_, 1.0, *qf, 0.0);
      instant::BidirectionalOptions bo;
      bo.criterion = problem_->criterion;
      const auto r = instant::BidirectionalPlanner(chain_, task(), bo).connect(0.0, *q0, 1.0, *qf, stop_);
      return r.met ? std::optional<Samples>(r.samples) : std::nullopt;
    }
    const auto& starts = roadmap_.node_paths.front();
    const auto& start = starts[static_cast<size_t>(i) % starts.size()];
    const double f = (i / static_cast<int>(starts.size()) + 0.5) /
                     std::ceil(static_cast<double>(options_.prime_upper_bound) / static_cast<double>(starts.size()));
    auto path = free_path(*problem_, 0.0, start.configuration(start.lower_bound() + f * start.length()), 1.0);
    if (path && periodic_) {
      const auto r = problem_->route_of(*path);
      path = r ? joiner_->close(*path, *r, options_.join_fraction) : std::nullopt;
    }
    return path;
  }

  // A primed path: its route (when it stayed in a class), a local optimum and perhaps the best
  void take_primed(const Samples& path, double cost) {
    const auto route = problem_->route_of(path);
    if (!route) return;
    LocalOptimum o{problem_->route_text(*route), {}, cost, 0.0, path};
    for (const auto& e : *route) {
      o.edges.push_back(roadmap_.graph->graph()[e].number);
      o.lower_bound += weight(e);
    }
    if (known_optimum(out_.local_optima, o.route, o.cost)) return;
    primed_.insert(*route);
    take_if_best(o);
    out_.local_optima.push_back(std::move(o));
  }

  // The DP baseline's deformed path as an upper bound (free ends; the DP refuses others). It needs
  // nothing of Steps 1-3: at two or more threads it runs beside them (dp_ahead_, started by run()),
  // filling the cores the sub-tasks leave idle; the same path either way.
  bool primes_with_dp() const { return options_.prime_with_dp && problem_in_.boundary() == rikc::PathBoundary::kFree; }
  struct DpPriming {
    DpResult dp;
    std::string failure;  // the DP's InvalidInput, if it could not run
    double seconds = 0.0;
  };
  DpPriming run_dp_priming() const {
    DpPriming p;
    const auto tp = Clock::now();
    try {  // exception boundary: the priming is optional; a DP that cannot join the task ends is no error of the solve
      p.dp = dynamic_programming(problem_in_, options_, options_.dp, RunControl{stop_, {}});
    } catch (const InvalidInput& e) {  // exception boundary
      p.failure = e.what();
    }
    p.seconds = seconds_since(tp);
    return p;
  }
  void start_dp_priming() {
    if (primes_with_dp() && thread_count() >= 2) dp_ahead_ = std::async(std::launch::async, [this] { return run_dp_priming(); });
  }
  void step5_prime_with_dp() {
    if (!primes_with_dp() || stopped("step 5")) return;
    report("step 5: priming", dp_ahead_.valid() ? "the DP baseline (" + std::to_string(options_.dp.times) + " times, run beside Steps 1-3)"
                                                : "the DP baseline (" + std::to_string(options_.dp.times) + " times)");
    const DpPriming p = dp_ahead_.valid() ? dp_ahead_.get() : run_dp_priming();
    if (!p.failure.empty()) report("step 5: priming", "no DP path: " + p.failure);
    out_.seconds.priming_dp = p.seconds;
    if (!p.dp.deformed) return;
    ++out_.complete_deformations;
    take_primed(p.dp.path, p.dp.cost);
    report("step 5: priming", "upper bound " + std::to_string(out_.best_cost) + " after the DP baseline");
  }

  // Step 5's first upper bound: the DP baseline's path, then the deformed instantaneous paths
  void step5_prime_upper_bound() {
    step5_prime_with_dp();
    if (options_.prime_upper_bound <= 0) return;
    const auto tp = Clock::now();
    for (int i = 0; i < options_.prime_upper_bound && !stopped("step 5"); ++i) {
      const auto initial = priming_path(i);
      if (!initial) continue;
      report("step 5: priming", "deforming instantaneous path " + std::to_string(i + 1) + " (" +
                                    std::to_string(complete_.nodes) + " nodes)", i, options_.prime_upper_bound);
      const deform::DeformOutcome r = deform::deform_path(chain_, task(), *initial, complete_, stop_);
      if (!deform::reached_optimiser(r.status)) continue;
      ++out_.complete_deformations;
      if (r.converged && r.stayed_in_class) take_primed(r.path, r.cost);
    }
    out_.seconds.deformation += seconds_since(tp);
    report("step 5: priming", "upper bound " + std::to_string(out_.best_cost) + " from " +
                                  std::to_string(options_.prime_upper_bound) + " instantaneous paths");
  }

  // Step 5: routes best-first by lower bound; each bounded by its windows, else searched. At two or
  // more threads routes are taken ahead of their commit: bounded by their windows with the best cost
  // known then, and the first initial path of each one the windows do not cull deformed on another
  // thread while the next routes are bounded (Ahead). Each route is then committed in the order
  // taken by the sequential loop's own iteration (step5_commit) with the best cost as it is then:
  // the committed window bound decides from the committed windows as the sequential loop would
  // (WindowBounds::route_bound; it mostly finds the windows it needs computed ahead), a cull ahead
  // is a cull (the best cost only falls), and a deformation ahead of a class the commit culls is
  // discarded; the routes taken past where the sequential loop stops go back to the queue, and the
  // windows computed ahead but never committed are dropped before the bound repair. The result is
  // the same at any thread count (a solve its budget stops excepted: where it stops depends on the
  // threads' timing).
  void step5_search() {
    const long in_flight_max = thread_count() - 1;  // complete deformations on other threads at once (0: no look-ahead)
    constexpr long kMaxBuiltAhead = 8;               // first initial paths built ahead of their commit
    std::deque<Ahead> ahead;
    auto last_report = Clock::now();
    const auto deforming = [&] {  // routes ahead whose first initial path is built (deformed or waiting to be)
      return std::count_if(ahead.begin(), ahead.end(), [](const Ahead& a) { return a.first && a.first->initial; });
    };
    const auto number = [&](std::deque<Ahead>::const_iterator it) {  // its class's, if committed in turn (progress)
      return out_.deformed_classes + 1 + std::count_if(ahead.cbegin(), it, [](const Ahead& a) { return a.first && a.first->initial; });
    };
    const auto ready = [](const Ahead& a) {  // to be committed without waiting
      return !a.first || !a.first->initial || (a.first->outcome.valid() && a.first->outcome.wait_for(std::chrono::seconds(0)) == std::future_status::ready);
    };
    for (;;) {
      // the deformations ahead started in the order taken, in_flight_max at a time
      long unfinished = 0;
      for (auto it = ahead.begin(); it != ahead.end(); ++it) {
        if (!it->first || !it->first->initial) continue;
        if (!it->first->outcome.valid() && unfinished < in_flight_max) launch_ahead(*it->first, number(it)), ++unfinished;
        else if (it->first->outcome.valid() && !ready(*it)) ++unfinished;
      }
      if (!ahead.empty() && ready(ahead.front())) {  // commit what is done, in order
        if (!step5_commit(&ahead.front(), last_report)) break;
        ahead.pop_front();
        continue;
      }
      // bound the next routes while the deformations run (their classes come in runs of similar
      // bounds: ch3_general takes up to 7 classes to deform in a row)
      if (in_flight_max > 0 && deforming() < kMaxBuiltAhead && may_take_ahead(ahead.size())) {
        ahead.push_back(take_ahead());
        continue;
      }
      if (!ahead.empty()) {
        // rather than wait for the front's deformation, deform the next one waiting on this thread
        const auto waiting = std::find_if(ahead.begin(), ahead.end(),
                                          [](const Ahead& a) { return a.first && a.first->initial && !a.first->outcome.valid(); });
        if (waiting != ahead.end()) {
          deform_ahead_here(*waiting->first, number(waiting));
          continue;
        }
        if (!step5_commit(&ahead.front(), last_report)) break;  // waits for the front's deformation
        ahead.pop_front();
        continue;
      }
      if (!step5_commit(nullptr, last_report)) break;
    }
    // the routes taken past the sequential loop's stop go back to the queue (the certificate's bound
    // and the promising count read it); their deformations ahead are waited for and discarded
    std::vector<std::pair<std::vector<RoadmapEdge>, double>> back;
    for (auto& a : ahead) {
      if (a.first && a.first->outcome.valid()) {
        a.first->outcome.wait();
        ++out_.deformations_ahead_discarded;
      }
      back.emplace_back(std::move(a.route), a.lower_bound);
    }
    queue_->give_back(std::move(back));
    if (windows_) windows_->forget_uncommitted();
  }

  // A route may be taken ahead while the sequential loop would take it with the best cost known
  // now (the commit checks again with the best cost as it is then)
  bool may_take_ahead(size_t ahead) {
    constexpr size_t kMaxAhead = 256;  // routes bounded ahead of the commits (culled ones commit at once)
    const double next_lb = queue_->peek_lower_bound();
    return ahead < kMaxAhead && std::isfinite(next_lb) && !(options_.cull && next_lb >= out_.best_cost) && !stop_.should_stop() &&
           !(options_.max_deformed_classes > 0 && out_.deformed_classes + static_cast<long>(ahead) >= options_.max_deformed_classes);
  }

  // The next route bounded by its windows ahead (not committed) and, unless they cull it with the
  // best cost known now, its first initial path built (launch_ahead deforms it)
  Ahead take_ahead() {
    Ahead a;
    queue_->next(a.route, a.lower_bound);
    try {  // exception boundary: the commit does the same again, and throws where the sequential loop would
      if (windows_) {
        const double lb2 = windows_->route_bound(a.route, options_.cull ? out_.best_cost : kInf, /*commit=*/false);
        if (options_.cull && lb2 >= out_.best_cost) return a;
      }
      if (outcomes_.count(a.route) > 0) return a;  // searched in an earlier round of the bound repair
      auto first = std::make_unique<FirstAttempt>();
      const auto tj = Clock::now();
      first->initial = initial_path(a.route, 0, &first->exists);
      first->join_seconds = seconds_since(tj);
      a.first = std::move(first);
    } catch (...) {  // exception boundary: (a route its commit may cull, or never reach)
      a.first.reset();
    }
    return a;
  }

  // A first initial path taken ahead deformed on another thread (deform_path reads the chain, the
  // task and the options only); `number`: its class's, if committed in turn (progress)
  void launch_ahead(FirstAttempt& f, long number) {
    report_ahead(number);
    f.outcome = std::async(std::launch::async, [this, initial = &*f.initial] { return deform_timed(*initial); });
  }
  // ... or on this thread, where it would wait for another
  void deform_ahead_here(FirstAttempt& f, long number) {
    report_ahead(number);
    std::promise<std::pair<deform::DeformOutcome, double>> done;
    try {  // exception boundary: kept for the commit to rethrow, as std::async keeps it (a discarded one never does)
      done.set_value(deform_timed(*f.initial));
    } catch (...) {  // exception boundary
      done.set_exception(std::current_exception());
    }
    f.outcome = done.get_future();
  }
  void report_ahead(long number) {
    char line[160];
    std::snprintf(line, sizeof line, "initial path 1 of class %ld (%d nodes, ahead of its commit)", number, complete_.nodes);
    step5_report("step 5: complete deformation", line);
    ++out_.deformations_ahead;
  }
  std::pair<deform::DeformOutcome, double> deform_timed(const Samples& initial) const {
    const auto td = Clock::now();
    deform::DeformOutcome r = deform::deform_path(chain_, task(), initial, complete_, stop_);
    return {std::move(r), seconds_since(td)};
  }

  // The sequential loop's iteration for the next route (a: the one taken ahead, nullptr: the
  // queue's next); false where that loop ends (its stop set)
  bool step5_commit(Ahead* a, Clock::time_point& last_report) {
    const double next_lb = a ? a->lower_bound : queue_->peek_lower_bound();
    if (!std::isfinite(next_lb)) {
      out_.stop = SolveStop::kExhausted;
      return false;
    }
    if (options_.cull && next_lb >= out_.best_cost) return false;
    if (stopped("step 5")) return false;
    if (options_.max_deformed_classes > 0 && out_.deformed_classes >= options_.max_deformed_classes) {
      out_.stop = SolveStop::kMaxDeformedClasses;
      return false;
    }
    std::vector<RoadmapEdge> route;
    double lb = 0.0;
    if (a) route = a->route, lb = a->lower_bound;
    else queue_->next(route, lb);
    const double subtask_bound = lb;
    if (windows_) {
      const double lb2 = windows_->route_bound(route, options_.cull ? out_.best_cost : kInf);
      if (options_.cull && lb2 >= out_.best_cost) {
        popped_bounds_.emplace_back(subtask_bound, lb2);
        ++out_.culled_by_window_bounds;
        if (a && a->first && a->first->outcome.valid()) {  // the best cost fell since it was taken
          a->first->outcome.wait();
          ++out_.deformations_ahead_discarded;
        }
        return true;
      }
      lb = std::max(lb, lb2);
    }
    ++out_.deformed_classes;
    popped_bounds_.emplace_back(subtask_bound, lb);
    search_class(route, lb, a ? a->first.get() : nullptr);
    if (control_.progress && seconds_since(last_report) > options_.progress_interval) {
      last_report = Clock::now();
      char line[200];
      std::snprintf(line, sizeof line, "%ld classes deformed, next lower bound %.6g, best cost %.6g", out_.deformed_classes,
                    queue_->peek_lower_bound(), out_.best_cost);
      step5_report("step 5", line);
    }
    return true;
  }

  // Step 5 and the bound repair. Every local optimum is a path of its class, a witness: over each
  // sub-task and each window computed on its route its cost (3.2) bounds the classes' minimum there
  // from above, so a sub-task or window bound above it came from a local optimum that was not the
  // minimum the certificate assumes (ch3_general: a window of sub-tasks 2-4 bounded by 23.72, where
  // a path of the class pays 5.17). The piece is then deformed again from the witness's path, and
  // its optimum falls to the smaller of the witness's cost and that deformation's (a sub-task
  // optimum found so joins the class's optima); the queue is built again on the repaired bounds and
  // searched again, the classes already searched keeping their outcomes, until nothing falls.
  void step5_search_and_repair() {
    for (int round = 1;; ++round) {
      step5_search();
      if (out_.stop == SolveStop::kTerminated || out_.stop == SolveStop::kMaxDeformedClasses) return;
      const auto tr = Clock::now();
      const int repaired = step5_repair_bounds();
      out_.seconds.bound_repair += seconds_since(tr);
      if (repaired == 0) return;
      if (stopped("step 5")) {  // stopped inside the repair: this round's counts stand, the queue's
        queue_.emplace(*roadmap_.graph, weight_function());  // bound is the repaired one (weaker, valid)
        return;
      }
      ++out_.repair_rounds;
      popped_bounds_.clear();
      out_.culled_by_window_bounds = 0, out_.deformed_classes = 0, out_.unsearched_classes = 0;
      out_.unsearched.clear();
      lowest_unsearched_ = lowest_unsearched_not_left_ = kInf;
      out_.stop = SolveStop::kCulled;
      queue_.emplace(*roadmap_.graph, weight_function());
      step5_report("step 5: bound repair", "round " + std::to_string(round) + ": the queue again on the repaired bounds");
    }
  }

  // The witnesses' costs against the bounds: sub-tasks first (their repair lowers the windows'
  // singles), then the windows computed. The number of pieces repaired.
  int step5_repair_bounds() {
    constexpr double kTolerance = 1e-3;  // the dense mesh's cost against the spline's: 1e-4 on a whole path (RikcRouteSolve.TheGamma2*)
    struct Witnessed {
      std::vector<RoadmapEdge> route;
      const Samples* path = nullptr;
    };
    std::vector<Witnessed> witnesses;
    for (const auto& o : out_.local_optima)
      if (auto route = problem_->route_of(o.path)) witnesses.push_back({std::move(*route), &o.path});
    const auto piece_cost = [&](const Samples& path, int k0, int k1) {
      return rikc_path_cost(chain_, problem_->criterion, path, problem_->subtask(k0).t0, problem_->subtask(k1).t1);
    };
    struct Violation {
      const Witnessed* witness = nullptr;
      int k0 = 0, len = 0;
      double bound = 0.0, cost = 0.0;
    };
    // the cheapest witness of each violated piece, in the order found (deterministic)
    const auto violations = [&](int len) {
      std::vector<Violation> found;
      std::map<std::pair<int, std::vector<RoadmapEdge>>, size_t> index;
      for (const auto& w : witnesses) {
        const int K = static_cast<int>(w.route.size());
        for (int k0 = 0; k0 + len <= K; ++k0) {
          const auto b = len == 1 ? std::optional<double>(weight(w.route[static_cast<size_t>(k0)]))
                                  : windows_->computed_bound(w.route, k0, len);
          if (!b || !(*b > 0.0)) continue;
          const double c = piece_cost(*w.path, k0, k0 + len - 1);
          if (!(c < *b * (1.0 - kTolerance))) continue;
          const auto key = std::make_pair(k0, std::vector<RoadmapEdge>(w.route.begin() + k0, w.route.begin() + k0 + len));
          const auto [it, fresh] = index.emplace(key, found.size());
          if (fresh) found.push_back({&w, k0, len, *b, c});
          else if (c < found[it->second].cost) found[it->second].witness = &w, found[it->second].cost = c;
        }
      }
      return found;
    };
    int repaired = 0;
    const auto note = [&](const Violation& v, bool deepened, double to) {
      ++repaired, ++out_.bound_repairs;
      out_.deepened_repairs += deepened ? 1 : 0;
      out_.worst_bound_violation = std::max(out_.worst_bound_violation, 1.0 - v.cost / v.bound);
      char line[320], deeper[64] = "";
      if (deepened) std::snprintf(deeper, sizeof deeper, ", deformed from it to %.6g", to);
      std::snprintf(line, sizeof line, "sub-tasks %d-%d: bound %.6g falls to the %.6g of %s%s", v.k0 + 1, v.k0 + v.len, v.bound,
                    v.cost, problem_->route_text(v.witness->route).c_str(), deeper);
      step5_report("step 5: bound repair", line);
    };
    for (const auto& v : violations(1)) {
      const RoadmapEdge e = v.witness->route[static_cast<size_t>(v.k0)];
      const auto& s = problem_->subtask(v.k0);
      auto& classes = classes_[static_cast<size_t>(v.k0)];
      const auto c = std::find_if(classes.begin(), classes.end(), [&](const auto& x) { return x.edge == e; });
      // deformed again from the witness's piece, as in Step 3
      deform::DeformOptions d = options_.deform;
      d.boundary = problem_->boundary_of(v.k0, v.k0);
      d.nodes = options_.subtask.nodes;
      d.required_times.clear();
      const auto piece = problem_->piece_on_task(*v.witness->path, s.t0, s.t1);
      deform::DeformOutcome r;
      if (piece) r = deform::deform_path(chain_, problem_->task.window(s.t0, s.t1), to_window(*piece, s.t0, s.t1), d, stop_);
      Samples path = r.converged ? from_window(r.path, s.t0, s.t1) : Samples{};
      const double cost = r.cost / (s.t1 - s.t0);
      const bool deepened = c != classes.end() && r.converged && r.stayed_in_class && problem_->classify(v.k0, path) == c->key &&
                            cost < v.cost;
      if (deepened) {  // a local optimum of the class Step 3 missed
        c->optima.push_back({std::move(path), cost});
        std::sort(c->optima.begin(), c->optima.end(), [](const auto& a, const auto& b) { return a.cost < b.cost; });
      }
      auto& to = repaired_.try_emplace(e, kInf).first->second;
      to = std::min(to, deepened ? cost : v.cost);
      cheapest_[static_cast<size_t>(v.k0)] = std::min(cheapest_[static_cast<size_t>(v.k0)], to);
      note(v, deepened, cost);
    }
    if (windows_)
      for (int len = 2; len <= windows_->window(); ++len)
        for (const auto& v : violations(len)) {
          bool deepened = false;  // (false from repair: nothing lowered, so the rounds end)
          if (!windows_->repair(v.witness->route, v.k0, v.len, v.cost, v.witness->path, &deepened)) continue;
          note(v, deepened, windows_->computed_optimum(v.witness->route, v.k0, v.len).value_or(0.0));
        }
    return repaired;
  }

  // Step 4's initial path v of a route: 0, every sub-task optimum rejoined around the coregular
  // times (else a chain of sweeps, else Step 4's joins, else the Step 2 seeds chained, else the
  // least-travel chain); then Step 4's
  // joins of every other optimum (parities alternating, then second-best optima). nullopt with *exists = false when there is no variant v.
  std::optional<Samples> initial_path(const std::vector<RoadmapEdge>& route, int v, bool* exists) {
    constexpr int kPreferredParity = 0;  // sub-tasks 1, 3, ...: as many optima as the other parity, or one more when K is odd
    *exists = true;
    std::optional<Samples> initial;
    if (v == 0) initial = joiner_->join_all(route, options_.join_fraction);
    if (v == 0 && !initial) initial = joiner_->sweep_chain(route);
    if (v > 0 || !initial) {
      const int w = v == 0 ? 0 : v - 1;
      auto built = joiner_->build(route, w % 2 == 0 ? kPreferredParity : 1 - kPreferredParity, w / 2);
      if (v == 0 && !built.path) built = joiner_->build(route, 1 - kPreferredParity, 0);
      *exists = built.status != JoinStatus::kNoSuchVariant;
      initial = std::move(built.path);
    }
    if (initial && periodic_) initial = joiner_->close(*initial, route, options_.join_fraction);
    // last, the Step 2 seeds, whose ends lie on the node paths away from the pinch where the joins
    // of the optima can miss: chained as they are (for periodic ends a cycle, else a chain closed)
    if (v == 0 && !initial) {
      initial = joiner_->seed_chain(route, 0, periodic_);
      if (!initial && periodic_) {
        initial = joiner_->seed_chain(route, 0, false);
        if (initial) initial = joiner_->close(*initial, route, options_.join_fraction);
      }
    }
    // then the least-travel chain (session 18): junctions where the sweeps travel least, for a
    // class whose optima's ends lie too far apart on their branches for any join or seed chain
    if (v == 0 && !initial) {
      initial = joiner_->least_travel_range(route, 0);
      if (initial && periodic_) initial = joiner_->close(*initial, route, options_.join_fraction);
    }
    return initial;
  }

  // One class taken from the queue: its initial paths deformed until one converges in the class
  // (and initial_paths_per_class of them), its local optima kept, or it counts as unsearched
  // (a class taken again in a later round of the bound repair keeps its outcome, counted with its new bound)
  void search_class(const std::vector<RoadmapEdge>& route, double lb, FirstAttempt* first) {
    if (const auto it = outcomes_.find(route); it != outcomes_.end()) {
      account_class(route, lb, it->second);
      return;
    }
    const std::string text = problem_->route_text(route);
    std::vector<LocalOptimum> in_class;
    bool searched = false;                     // a deformation converged in the class
    bool left = false, not_converged = false;  // why not, if not
    double closure = kInf;                     // the cheapest local minimum on the class's boundary
    const int paths = options_.initial_paths_per_class;
    for (int v = 0; v < paths || (!searched && v < paths + options_.retry_initial_paths); ++v) {
      const bool ahead = v == 0 && first;  // built (and deformed) ahead
      std::optional<std::pair<deform::DeformOutcome, double>> deformed_ahead;
      if (ahead && first->outcome.valid()) deformed_ahead = first->outcome.get();  // (before its initial path is moved)
      const auto tj = Clock::now();
      bool exists = true;
      const auto initial = ahead ? std::move(first->initial) : initial_path(route, v, &exists);
      if (ahead) exists = first->exists;
      out_.seconds.join += ahead ? first->join_seconds : seconds_since(tj);
      if (!initial) {
        if (exists) ++out_.initial_path_failures;
        continue;
      }
      deform::DeformOutcome r;
      bool same_route = false;
      // a slip (the path ended in another class without touching the boundary between them: nodes
      // too sparse next to a pinch let it across) is deformed again on twice the nodes; when that
      // does not converge, the first outcome stands
      for (const deform::DeformOptions* d : {&complete_, &dense_}) {
        deform::DeformOutcome attempt;
        if (d == &complete_ && deformed_ahead) {
          attempt = std::move(deformed_ahead->first);
          out_.seconds.deformation += deformed_ahead->second;
        } else {
          const auto td = Clock::now();
          char line[160];
          std::snprintf(line, sizeof line, "initial path %d of class %ld (%d nodes%s, lower bound %.6g)", v + 1,
                        out_.deformed_classes, d->nodes, d == &dense_ ? ", again after a slip" : "", lb);
          step5_report("step 5: complete deformation", line);
          attempt = deform::deform_path(chain_, task(), *initial, *d, stop_);
          out_.seconds.deformation += seconds_since(td);
        }
        if (deform::reached_optimiser(attempt.status)) ++out_.complete_deformations;
        const bool usable = deform::reached_optimiser(attempt.status) && attempt.converged;
        if (d == &dense_ && !usable) break;  // the slipped outcome stands
        r = std::move(attempt);
        if (!usable) break;
        const auto deformed_route = problem_->route_of(r.path);
        same_route = deformed_route && *deformed_route == route;
        if (same_route || !r.stayed_in_class || !options_.redeform_slips) break;
        ++out_.slips_redeformed;
      }
      if (!deform::reached_optimiser(r.status) || !r.converged) {
        not_converged = true;
        continue;
      }
      if (!r.stayed_in_class || !same_route) {
        ++out_.left_class;
        left = true;
        if (same_route && r.at_singularity) {  // converged on the class's boundary: a local minimum of its closure
          ++out_.left_at_boundary;
          closure = std::min(closure, r.cost);
        }
        continue;
      }
      searched = true;
      if (known_optimum(in_class, text, r.cost) || known_optimum(out_.local_optima, text, r.cost)) {
        refine_known_optimum(in_class, text, r);  // the same optimum, perhaps a little cheaper (a primed one)
        refine_known_optimum(out_.local_optima, text, r);
        continue;
      }
      LocalOptimum o{text, {}, r.cost, lb, r.path};
      for (const auto& e : route) o.edges.push_back(roadmap_.graph->graph()[e].number);
      take_if_best(o);
      in_class.push_back(std::move(o));
    }
    for (auto& o : in_class) out_.local_optima.push_back(std::move(o));
    const ClassOutcome outcome{searched, left, not_converged, closure};
    outcomes_.emplace(route, outcome);
    account_class(route, lb, outcome);
  }

  // A class taken from the queue with the bound lb: its local optima carry lb, and a class not
  // searched stays in the certificate
  void account_class(const std::vector<RoadmapEdge>& route, double lb, const ClassOutcome& outcome) {
    const std::string text = problem_->route_text(route);
    const bool was_primed = primed_.count(route) > 0;  // the priming found it before its bound was known
    for (auto& o : out_.local_optima)
      if (o.route == text) o.lower_bound = lb;  // (a primed one's: its bound once known, or repaired)
    const auto& [searched, left, not_converged, closure] = outcome;
    if (!searched && !was_primed) {  // not searched: it stays in the certificate
      // with a local minimum of its closure (its infimum, when it has no interior minimum, lies on
      // its boundary) it stays with that bound, less the discretisation margin
      const double bound = std::isfinite(closure) ? std::max(lb, (1.0 - options_.optimum_tolerance) * closure) : lb;
      ++out_.unsearched_classes;
      lowest_unsearched_ = std::min(lowest_unsearched_, bound);
      if (!left || not_converged) lowest_unsearched_not_left_ = std::min(lowest_unsearched_not_left_, bound);
      if (out_.unsearched.size() < 100)
        out_.unsearched.push_back({text, bound,
                                   std::isfinite(closure) ? "on its boundary" : left ? "left its class" : not_converged ? "not converged" : "no initial path"});
    }
  }

  // The bounds of what was not searched, the promising counts, the gap and the certificates
  void certify() {
    if (atlas_) {
      const auto c = atlas_->counts();
      out_.whole_node_paths_served = c.served, out_.whole_node_path_components = c.traced, out_.whole_node_paths_unseeded = c.unseeded;
    }
    if (windows_) {
      out_.window_bounds_computed = windows_->computed();
      out_.window_bounds_failed = windows_->failed();
      out_.window_bounds_lowered_by_least_travel = windows_->lowered_by_least_travel();
      out_.seconds.window_bounds = windows_->seconds();
    }
    // without a queue (stopped in Step 1) every class is unsearched with the bound 0
    const double queue_lb = queue_ ? queue_->peek_lower_bound() : 0.0;
    out_.lower_bound_not_deformed = std::min(queue_lb, lowest_unsearched_);
    // promising: every class with a lower bound below the best cost, deformed or not; by the
    // sub-task bounds alone (the thesis's count) and with the window bounds of the routes taken
    for (const auto& [sub, with_windows] : popped_bounds_) {
      if (sub < out_.best_cost) ++out_.promising_classes;
      if (with_windows < out_.best_cost) ++out_.promising_after_window_bounds;
    }
    count_untaken_promising();
    out_.gap = std::isfinite(out_.lower_bound_not_deformed) ? out_.best_cost - out_.lower_bound_not_deformed : 0.0;
    out_.certified = std::isfinite(out_.best_cost) && out_.gap <= 0.0;
    out_.lower_bound_without_left = std::min(queue_lb, lowest_unsearched_not_left_);
    out_.certified_without_left = std::isfinite(out_.best_cost) && out_.best_cost <= out_.lower_bound_without_left;
    std::sort(out_.local_optima.begin(), out_.local_optima.end(), [](const auto& a, const auto& b) { return a.cost < b.cost; });
    if (periodic_) {  // back in the task's own time
      out_.best_path = unshift(out_.best_path, bt_.shift, chain_, task_in_);
      for (auto& o : out_.local_optima) o.path = unshift(o.path, bt_.shift, chain_, task_in_);
    }
    out_.seconds.total = seconds_since(t_start_);
    report("done", std::string(to_string(out_.stop)) + "; best cost " + std::to_string(out_.best_cost) + ", " +
                       std::to_string(out_.deformed_classes) + " classes deformed");
  }

  // routes never taken with a sub-task bound below the best cost (up to max_counted_routes; a
  // terminated solve counts the first 4096 only, to stay within its budget's margin)
  void count_untaken_promising() {
    if (!queue_) {
      out_.promising_counted = false;
      return;
    }
    std::vector<RoadmapEdge> route;
    double lb = 0.0;
    long counted = 0;
    while (queue_->peek_lower_bound() < out_.best_cost) {
      if (++counted > options_.max_counted_routes || (out_.stop == SolveStop::kTerminated && counted % 4096 == 0)) {
        out_.promising_counted = false;
        break;
      }
      queue_->next(route, lb);
      ++out_.promising_classes;
      ++out_.promising_after_window_bounds;
    }
  }

  const rikc::Problem& problem_in_;
  const rikc::PlanarChain& chain_;
  const rikc::TaskManipulationPath& task_in_;
  const roadmap::BifurcationModel& model_;
  const SolveOptions& options_;
  const RunControl& control_;
  const Clock::time_point t_start_ = Clock::now();
  const TerminationCondition stop_;
  const BoundaryTask bt_;
  const bool periodic_;
  SolveResult out_;
  roadmap::Roadmap roadmap_;
  std::optional<GlobalProblem> problem_;
  std::vector<std::vector<SubtaskClassData>> classes_;
  std::vector<double> cheapest_;
  std::optional<RouteQueue> queue_;
  std::optional<RouteJoiner> joiner_;
  deform::DeformOptions complete_, dense_;  // the complete deformations' nodes, and twice as many for slips
  std::optional<selfmotion::SelfMotionAtlas> atlas_;  // bb.whole_node_paths (before windows_: their deformations read it)
  std::optional<WindowBounds> windows_;
  std::set<std::vector<RoadmapEdge>> primed_;                 // classes whose optimum the priming found
  std::map<std::vector<RoadmapEdge>, ClassOutcome> outcomes_;  // of every class searched (kept across the repair's rounds)
  std::map<RoadmapEdge, double> repaired_;                     // sub-task bounds lowered by the bound repair
  std::vector<std::pair<double, double>> popped_bounds_;      // (sub-task bound, with the window bound) of every route taken
  double lowest_unsearched_ = kInf;
  std::future<DpPriming> dp_ahead_;  // the DP priming beside Steps 1-3 (waited for by its destructor when unused)
  Clock::time_point last_step5_report_ = Clock::now();
  double lowest_unsearched_not_left_ = kInf;                  // ... but those that only left
};

}  // namespace

const char* to_string(SolveStop stop) {
  switch (stop) {
    case SolveStop::kCulled: return "culled: every class left has a lower bound above the best cost";
    case SolveStop::kExhausted: return "every class deformed";
    case SolveStop::kTerminated: return "time budget";
    case SolveStop::kMaxDeformedClasses: return "max_deformed_classes";
  }
  return "?";
}

void SolveOptions::validate() const {
  roadmap.validate();
  subtask.validate();
  deform.validate();
  if (initial_paths_per_class < 1) throw InvalidInput("bb.initial_paths_per_class: expected at least 1");
  if (retry_initial_paths < 0) throw InvalidInput("bb.retry_initial_paths: expected 0 or more");
  if (complete_nodes_per_subtask < 2) throw InvalidInput("bb.complete_nodes_per_subtask: expected at least 2");
  if (!(time_budget > 0.0)) throw InvalidInput("bb.time_budget: expected a positive number of seconds");
  if (max_deformed_classes < 0) throw InvalidInput("bb.max_deformed_classes: expected 0 (no limit) or more");
  if (bound_window < 1) throw InvalidInput("bb.bound_window: expected 1 (the sub-task bounds alone) or more sub-tasks");
  if (threads < 0) throw InvalidInput("bb.threads: expected 0 (every core) or more threads");
}

deform::DeformOptions complete_deform_options(const deform::DeformOptions& base, const roadmap::Roadmap& roadmap,
                                              int nodes_per_subtask) {
  deform::DeformOptions d = base;
  d.required_times.clear();
  d.node_times.clear();
  // nodes per sub-task in proportion to its duration (base.nodes over the whole task), at least
  // nodes_per_subtask in each: the coregular times are nodes
  for (const auto& s : roadmap.subtasks) {
    const int n = std::max(nodes_per_subtask, static_cast<int>(std::ceil((s.t1 - s.t0) * (base.nodes - 1))));
    for (int i = 0; i < n; ++i) d.node_times.push_back(s.t0 + (s.t1 - s.t0) * i / n);
  }
  d.node_times.push_back(1.0);
  d.nodes = static_cast<int>(d.node_times.size());
  return d;
}

SolveOptions for_problem(const SolveOptions& options, const rikc::Problem& problem) {
  SolveOptions o = options;
  o.deform.criterion = problem.criterion();
  o.deform.boundary = problem.boundary();
  o.roadmap.criterion = problem.criterion();
  return o;
}

SolveOptions free_end_options(const SolveOptions& options, const rikc::Problem& problem, const std::string& planner) {
  SolveOptions o = for_problem(options, problem);
  o.validate();
  if (problem.boundary() != rikc::PathBoundary::kFree)
    throw InvalidInput("deform.boundary: " + planner + " supports free task ends, not " + rikc::to_string(problem.boundary()) +
                       " (bbplan solve handles all of them)");
  return o;
}

SolveResult solve(const rikc::Problem& problem, const roadmap::BifurcationModel& model, const SolveOptions& options,
                  const RunControl& control) {
  const SolveOptions o = for_problem(options, problem);
  o.validate();
  return Solve(problem, model, o, control).run();
}

SolveResult solve(const rikc::Problem& problem, const SolveOptions& options, const RunControl& control) {
  const auto model = arms::bifurcation_model_for(problem.chain(), problem.task().space());
  return solve(problem, *model, options, control);
}

}  // namespace bb::global
