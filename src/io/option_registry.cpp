#include "io/option_registry.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

namespace bb::io {
namespace {

using nlohmann::json;

// A numeric option held by the member that `ref` selects (a generic lambda: Config& -> T&).
template <class Ref>
Option number(std::string section, std::string key, std::string doc, Ref ref) {
  Option o{std::move(section), std::move(key), std::move(doc), nullptr, nullptr};
  o.read = [ref](const ConfigNode& n, Config& c) {
    auto& v = ref(c);
    using T = std::remove_reference_t<decltype(v)>;
    if constexpr (std::is_floating_point_v<T>) v = n.as_double();
    else v = static_cast<T>(n.as_int());
  };
  o.value = [ref](const Config& c) { return json(ref(c)); };
  return o;
}

// A time budget in seconds: a positive number, "none" (the default) being infinity.
template <class Ref>
Option budget(std::string section, std::string key, std::string doc, Ref ref) {
  Option o{std::move(section), std::move(key), std::move(doc), nullptr, nullptr};
  o.read = [ref](const ConfigNode& n, Config& c) {
    if (n.is_scalar() && n.as_string() == "none") ref(c) = std::numeric_limits<double>::infinity();
    else ref(c) = n.as_double();
  };
  o.value = [ref](const Config& c) {
    const double v = ref(c);
    return std::isfinite(v) ? json(v) : json(nullptr);
  };
  return o;
}

template <class Ref>
Option flag(std::string section, std::string key, std::string doc, Ref ref) {
  Option o{std::move(section), std::move(key), std::move(doc), nullptr, nullptr};
  o.read = [ref](const ConfigNode& n, Config& c) { ref(c) = n.as_bool(); };
  o.value = [ref](const Config& c) { return json(ref(c)); };
  return o;
}

// An enumeration written by name: to_name(value) for every value in `values`.
template <class E, class Ref, class Name>
Option choice(std::string section, std::string key, std::string doc, Ref ref, std::vector<E> values, Name to_name) {
  Option o{std::move(section), std::move(key), std::move(doc), nullptr, nullptr};
  o.read = [ref, values, to_name](const ConfigNode& n, Config& c) {
    const std::string s = n.as_string();
    std::string list;
    for (const E v : values) {
      if (s == to_name(v)) {
        ref(c) = v;
        return;
      }
      list += (list.empty() ? "" : ", ") + std::string(to_name(v));
    }
    n.fail("expected one of " + list + ", got '" + s + "'");
  };
  o.value = [ref, to_name](const Config& c) { return json(to_name(ref(c))); };
  return o;
}

const char* criterion_name(rikc::Criterion c) { return c == rikc::Criterion::kJointVelocity ? "joint" : "actuator"; }

std::vector<Option> planner_options() {
  const auto p = [](const char* key, const char* doc, auto ref) { return number("planner", key, doc, ref); };
  std::vector<Option> v{
      choice("planner", "criterion",
             "actuator: minimum actuator-velocity norm, W = J_phi^T J_phi (2.33); joint: minimum joint-velocity norm, W = I",
             [](auto& c) -> auto& { return c.planner.criterion; },
             std::vector<rikc::Criterion>{rikc::Criterion::kActuatorVelocity, rikc::Criterion::kJointVelocity}, criterion_name),
      p("t_start", "start time, where the start configuration realises x(t_start)", [](auto& c) -> auto& { return c.planner.t_start; }),
      p("t_stop", "stop time; below t_start the path is planned backward in time", [](auto& c) -> auto& { return c.planner.t_stop; }),
      p("max_step", "largest step in t (and so the sampling of path.csv at most)", [](auto& c) -> auto& { return c.planner.max_step; }),
      p("initial_step", "first step", [](auto& c) -> auto& { return c.planner.initial_step; }),
      p("min_step", "a step below this ends the path (step_underflow)", [](auto& c) -> auto& { return c.planner.min_step; }),
      p("relative_tolerance", "local error control of the Runge-Kutta step on q, relative part",
        [](auto& c) -> auto& { return c.planner.relative_tolerance; }),
      p("absolute_tolerance", "... and absolute part", [](auto& c) -> auto& { return c.planner.absolute_tolerance; }),
      p("task_tolerance", "largest accepted task error |f(q) - x(t)| at a stored sample",
        [](auto& c) -> auto& { return c.planner.task_tolerance; }),
      p("newton_tolerance", "target of the Newton correction after each step (max-norm)",
        [](auto& c) -> auto& { return c.planner.newton_tolerance; }),
      p("max_newton_iterations", "Newton iterations per step", [](auto& c) -> auto& { return c.planner.max_newton_iterations; }),
      p("event_tolerance", "limit saturations and releases are located in time to this",
        [](auto& c) -> auto& { return c.planner.event_tolerance; }),
      p("max_condition", "cond(J) beyond which the path ends as singular", [](auto& c) -> auto& { return c.planner.max_condition; }),
      p("rank_tolerance", "relative pivot threshold for rank(J S) < m", [](auto& c) -> auto& { return c.planner.rank_tolerance; }),
      p("max_steps", "step budget", [](auto& c) -> auto& { return c.planner.max_steps; }),
  };
  for (auto& o : v)
    if (o.key == "t_start" || o.key == "t_stop") {
      auto read = o.read;
      o.read = [read](const ConfigNode& n, Config& c) {
        if (n.as_double() < 0.0 || n.as_double() > 1.0) n.fail("expected a time in [0, 1]");
        read(n, c);
      };
    }
  Option presaturated{"planner", "presaturated",
                      "coordinates held at a limit throughout, e.g. [{coordinate: qc3, limit: lower}] (Sec. 4.4.1)", nullptr,
                      nullptr};
  presaturated.read = [](const ConfigNode& ps, Config& c) {
    for (size_t i = 0; i < ps.size(); ++i) {
      const ConfigNode e = ps[i];
      e.allow_keys({"coordinate", "limit"});
      const auto name = e.at("coordinate").as_string();
      int index = -1;
      for (int k = 0; k < c.chain->joint_coordinates(); ++k)
        if (c.chain->coordinate_name(k) == name) index = k;
      if (index < 0) e.at("coordinate").fail("no joint coordinate named '" + name + "'");
      c.planner.presaturated.push_back({index, e.at("limit").as_choice({"lower", "upper"}) == "upper"});
    }
  };
  presaturated.value = [](const Config& c) {
    json a = json::array();
    for (const auto& held : c.planner.presaturated)
      a.push_back({{"coordinate", c.chain ? c.chain->coordinate_name(held.coordinate) : std::to_string(held.coordinate)},
                   {"limit", held.upper ? "upper" : "lower"}});
    return a;
  };
  v.push_back(std::move(presaturated));
  return v;
}

std::vector<Option> deform_options() {
  const auto d = [](const char* key, const char* doc, auto ref) { return number("deform", key, doc, ref); };
  Option required{"deform", "required_times", "times that must be nodes (the crossings of bifurcation branches)", nullptr, nullptr};
  required.read = [](const ConfigNode& n, Config& c) { c.deform.required_times = n.as_doubles(); };
  required.value = [](const Config& c) { return json(c.deform.required_times); };
  std::vector<Option> v{
      choice("deform", "boundary", "free, fixed, fixed_start, fixed_end or periodic ends (Sec. 3.2.2)",
             [](auto& c) -> auto& { return c.deform.boundary; },
             std::vector<rikc::PathBoundary>{rikc::PathBoundary::kFree, rikc::PathBoundary::kFixed, rikc::PathBoundary::kPeriodic,
                                             rikc::PathBoundary::kFixedStart, rikc::PathBoundary::kFixedEnd},
             [](rikc::PathBoundary b) { return rikc::to_string(b); }),
      d("nodes", "initial number of spline nodes k", [](auto& c) -> auto& { return c.deform.nodes; }),
      std::move(required),
      d("arc_half_width", "s: each node's self-motion path is traced at most this far each way (W arc length)",
        [](auto& c) -> auto& { return c.deform.arc_half_width; }),
      d("recentre_within", "a round that may re-centre stops once an iterate is this close to +-s (W arc length) and re-centres there (0: converges first)",
        [](auto& c) -> auto& { return c.deform.recentre_within; }),
      choice("deform", "compliance_spline",
             "VSA arms: the joint compliances' spline in log q_c (default; stays inside q_c > 0) or linear in q_c (Sec. 3.6)",
             [](auto& c) -> auto& { return c.deform.compliance_spline; },
             std::vector<deform::ComplianceSpline>{deform::ComplianceSpline::kLog, deform::ComplianceSpline::kLinear},
             [](deform::ComplianceSpline s) { return deform::to_string(s); }),
      d("task_error_threshold", "largest accepted task error (3.14); above it the nodes are doubled",
        [](auto& c) -> auto& { return c.deform.task_error_threshold; }),
      d("max_refinements", "doublings of the nodes at most", [](auto& c) -> auto& { return c.deform.max_refinements; }),
      d("max_recentrings", "re-centrings at most", [](auto& c) -> auto& { return c.deform.max_recentrings; }),
      choice("deform", "optimizer", "ipopt (interior point), nlopt_lbfgs or nlopt_slsqp",
             [](auto& c) -> auto& { return c.deform.optimizer; },
             std::vector<deform::Optimizer>{deform::Optimizer::kIpopt, deform::Optimizer::kNloptLbfgs, deform::Optimizer::kNloptSlsqp},
             [](deform::Optimizer o) { return deform::to_string(o); }),
      d("tolerance", "Ipopt's tol", [](auto& c) -> auto& { return c.deform.ipopt.tolerance; }),
      d("max_iterations", "Ipopt's max_iter", [](auto& c) -> auto& { return c.deform.ipopt.max_iterations; }),
      choice("deform", "form",
             "Ipopt's problem where the Hessian is exact: auto (sparse, then dense from its iterate after crawl_iterations consecutive regularised steps), sparse or dense",
             [](auto& c) -> auto& { return c.deform.ipopt.form; },
             std::vector<deform::DeformationForm>{deform::DeformationForm::kAuto, deform::DeformationForm::kSparse, deform::DeformationForm::kDense},
             [](deform::DeformationForm f) { return deform::to_string(f); }),
      choice("deform", "linear_solver",
             "Ipopt's linear solver: ldl (the toolkit's reentrant factorisations, so deformations on several threads run at once: the dense form by an LDL^T, the sparse form by a block LDL^T over its knots with Bunch-Kaufman pivoting inside each) or mumps (one Ipopt solve at a time in the process)",
             [](auto& c) -> auto& { return c.deform.ipopt.linear_solver; },
             std::vector<deform::LinearSolver>{deform::LinearSolver::kMumps, deform::LinearSolver::kLdl},
             [](deform::LinearSolver s) { return deform::to_string(s); }),
      d("crawl_iterations", "form auto: consecutive regularised sparse steps before the dense form takes over",
        [](auto& c) -> auto& { return c.deform.ipopt.crawl_iterations; }),
      flag("deform", "exact_hessian", "Ipopt with the exact Hessian where W is separable; limited-memory otherwise or when false",
           [](auto& c) -> auto& { return c.deform.ipopt.exact_hessian; }),
  };
  return v;
}

std::vector<Option> bb_options() {
  const auto b = [](const char* key, const char* doc, auto ref) { return number("bb", key, doc, ref); };
  return {
      b("samples_per_node", "Step 2: configurations sampled on each bb-node's self-motion path",
        [](auto& c) -> auto& { return c.bb.subtask.samples_per_node; }),
      b("bound_offset", "fraction of an open node path's length between a sample and its bound",
        [](auto& c) -> auto& { return c.bb.subtask.bound_offset; }),
      b("seeds_per_class", "Step 2: initial paths kept per sub-task class", [](auto& c) -> auto& { return c.bb.subtask.seeds_per_class; }),
      b("subtask_nodes", "Step 3: spline nodes of a sub-task deformation (free ends)",
        [](auto& c) -> auto& { return c.bb.subtask.nodes; }),
      flag("bb", "subtask_node_pieces", "Step 3: the nodes' +-s self-motion paths cut from one trace of each component at each node time, not traced per deformation (off: a class-boundary outcome's classification is sensitive to it)",
           [](auto& c) -> auto& { return c.bb.subtask.node_pieces; }),
      b("complete_nodes_per_subtask", "Step 5: nodes of a complete deformation in each sub-task, at least",
        [](auto& c) -> auto& { return c.bb.complete_nodes_per_subtask; }),
      b("initial_paths_per_class", "Step 5: initial paths per route", [](auto& c) -> auto& { return c.bb.initial_paths_per_class; }),
      b("retry_initial_paths", "Step 5: further initial paths for a route none of whose deformations stayed in its class",
        [](auto& c) -> auto& { return c.bb.retry_initial_paths; }),
      b("prime_upper_bound", "instantaneous paths deformed before Step 5 for a first upper bound (0: none, as the thesis)",
        [](auto& c) -> auto& { return c.bb.prime_upper_bound; }),
      flag("bb", "redeform_slips", "Step 5: a deformation that slipped into another class, deformed again on twice the nodes",
           [](auto& c) -> auto& { return c.bb.redeform_slips; }),
      flag("bb", "whole_node_paths", "Step 5: nodes at the complete node times get the whole component of their self-motion manifold (traced once per solve), not +-s",
           [](auto& c) -> auto& { return c.bb.whole_node_paths; }),
      flag("bb", "prime_with_dp", "free ends: the DP baseline (its grid: the dp section) primes the upper bound before Step 5",
           [](auto& c) -> auto& { return c.bb.prime_with_dp; }),
      b("bound_window", "sub-tasks per window of the window bounds (1: the sub-task bounds alone, as the thesis)",
        [](auto& c) -> auto& { return c.bb.bound_window; }),
      flag("bb", "cull", "false deforms every class (all local optima of a small task)", [](auto& c) -> auto& { return c.bb.cull; }),
      flag("bb", "route_dp_seed", "3R-VSA routes: Step 5 seeds each route with the DP over its feasible self-motion paths (false: the midlines)",
           [](auto& c) -> auto& { return c.bb.route_dp_seed; }),
      b("route_bound_window", "3R-VSA routes: sub-tasks per window of the window bounds (1: the sub-task bounds alone, as the thesis)",
        [](auto& c) -> auto& { return c.bb.route_bound_window; }),
      budget("bb", "time_budget", "seconds for the whole solve (none: no limit)", [](auto& c) -> auto& { return c.bb.time_budget; }),
      b("max_deformed_classes", "classes deformed at most (0: no limit)", [](auto& c) -> auto& { return c.bb.max_deformed_classes; }),
      b("roadmap_seeds", "random seeds of the manifold search at the task ends",
        [](auto& c) -> auto& { return c.bb.roadmap.search.seeds; }),
      b("progress_interval", "seconds between Step 5's progress lines on stderr",
        [](auto& c) -> auto& { return c.bb.progress_interval; }),
      b("threads", "threads of Steps 2-3 (one sub-task each), of the window bounds (one initial path each; Ch. 3) and of Step 5 (classes deformed ahead of their commit) (0: every core); the results are the same at any count, but for a solve its time budget stops",
        [](auto& c) -> auto& { return c.bb.threads; }),
  };
}

std::vector<Option> baseline_options() {
  return {
      number("multistart", "seeds", "equally spaced starts on the start self-motion manifold(s)",
             [](auto& c) -> auto& { return c.multistart.seeds; }),
      number("multistart", "optimum_tolerance", "relative cost difference below which two optima of one class are one",
             [](auto& c) -> auto& { return c.multistart.optimum_tolerance; }),
      budget("multistart", "time_budget", "seconds (none: no limit)", [](auto& c) -> auto& { return c.multistart.time_budget; }),
      number("dp", "times", "task times of the ladder graph", [](auto& c) -> auto& { return c.dp.times; }),
      number("dp", "spacing", "W-arc length between the samples of a self-motion manifold", [](auto& c) -> auto& { return c.dp.spacing; }),
      number("dp", "max_joint_step", "largest joint step (rad) between consecutive times",
             [](auto& c) -> auto& { return c.dp.max_joint_step; }),
      number("dp", "search_seeds", "manifold-search seeds per time", [](auto& c) -> auto& { return c.dp.search_seeds; }),
  };
}

}  // namespace

std::string Option::default_text() const {
  const json v = value(Config{});
  if (v.is_null()) return "none";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v.get<double>());
    return buf;
  }
  return v.dump();
}

const std::vector<Option>& option_registry() {
  static const std::vector<Option> all = [] {
    std::vector<Option> v;
    for (auto part : {planner_options(), deform_options(), bb_options(), baseline_options()})
      for (auto& o : part) v.push_back(std::move(o));
    return v;
  }();
  return all;
}

std::vector<const Option*> options_in(const std::string& section) {
  std::vector<const Option*> out;
  for (const auto& o : option_registry())
    if (o.section == section) out.push_back(&o);
  return out;
}

const Option& option(const std::string& path) {
  for (const auto& o : option_registry())
    if (o.path() == path) return o;
  throw InvalidInput("no config option " + path);
}

void read_section(const ConfigNode& node, const std::string& section, Config& config) {
  const auto options = options_in(section);
  std::vector<std::string> keys;
  for (const auto* o : options) keys.push_back(o->key);
  node.allow_keys(keys);
  for (const auto* o : options)
    if (auto v = node.find(o->key)) o->read(*v, config);
}

nlohmann::json resolved_options(const Config& config) {
  json out = json::object();
  for (const auto& o : option_registry()) out[o.section][o.key] = o.value(config);
  return out;
}

std::string options_help(const std::vector<std::string>& sections) {
  std::string out = "Config options (YAML key path, default, meaning; docs/config.md):\n";
  for (const auto& s : sections)
    for (const auto* o : options_in(s)) {
      char line[512];
      std::snprintf(line, sizeof line, "  %-34s %-8s %s\n", o->path().c_str(), o->default_text().c_str(), o->doc.c_str());
      out += line;
    }
  return out;
}

}  // namespace bb::io
