#include "deform/ipopt_deformation.hpp"

#include "deform/ipopt_clock.hpp"
#include "deform/ipopt_run.hpp"
#include "deform/ldl_linear_solver.hpp"
#include "deform/mumps_save_estimate.hpp"
#include "deform/sparse_deformation.hpp"

#include <IpIpoptApplication.hpp>
#include <IpIpoptCalculatedQuantities.hpp>
#include <IpIpoptData.hpp>
#include <IpOrigIpoptNLP.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <IpTNLPAdapter.hpp>
#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <string>
#include <cmath>

namespace bb::deform {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// IpoptOptions::arc_stop_distance: watches the iterates for one within the distance of a bound
// that only the prescribed arc length s sets (not a limit or a bifurcation), where path_deformer
// re-centres the node's self-motion path and solves again anyway: converging onto that bound first
// is wasted (session 25: 62% of the iterations of the rounds ending so on ch3_general).
class ArcStop {
 public:
  /// n: the solve's variables (the first problem.variables() of them the self-motion positions)
  ArcStop(const ReducedDeformation& problem, double distance, Index n) : distance_(distance) {
    if (!(distance_ > 0.0)) return;
    Eigen::VectorXd lo, hi;
    problem.bounds(lo, hi);
    for (int v = 0; v < problem.variables(); ++v) {
      const auto& path = problem.node_path(problem.node_of_variable(v));
      if (path.closed()) continue;
      if (path.lower_stop().reason == selfmotion::StopReason::kMaxArcLength) bounds_.push_back({v, lo[v], -1.0});
      if (path.upper_stop().reason == selfmotion::StopReason::kMaxArcLength) bounds_.push_back({v, hi[v], 1.0});
    }
    if (!bounds_.empty()) x_.resize(static_cast<size_t>(n));
  }
  /// True (and the variables there kept) when the current iterate of a regular-mode iteration lies
  /// within the distance of such a bound.
  bool reached(Ipopt::AlgorithmMode mode, const Ipopt::IpoptData* data, Ipopt::IpoptCalculatedQuantities* cq) {
    if (bounds_.empty() || mode != Ipopt::RegularMode || !data || !cq) return false;
    auto* orig = dynamic_cast<Ipopt::OrigIpoptNLP*>(Ipopt::GetRawPtr(cq->GetIpoptNLP()));
    auto* adapter = orig ? dynamic_cast<Ipopt::TNLPAdapter*>(Ipopt::GetRawPtr(orig->nlp())) : nullptr;
    if (!adapter || !Ipopt::IsValid(data->curr())) return false;
    adapter->ResortX(*data->curr()->x(), x_.data());  // (the caller's order, fixed variables included)
    for (const auto& b : bounds_)
      if (b.side * (b.value - x_[static_cast<size_t>(b.variable)]) < distance_) reached_ = true;
    return reached_;
  }
  [[nodiscard]] bool stopped() const { return reached_; }
  /// the variables within the distance of their arc bound at the last iterate (after a stop)
  void at_bound(const Eigen::VectorXd& u, std::vector<int>& out) const {
    for (const auto& b : bounds_)
      if (b.side * (b.value - u[b.variable]) < distance_ && std::find(out.begin(), out.end(), b.variable) == out.end())
        out.push_back(b.variable);
    std::sort(out.begin(), out.end());
  }

 private:
  struct Bound {
    int variable;
    double value;
    double side;  // +1: an upper bound, -1: a lower one
  };
  double distance_;
  std::vector<Bound> bounds_;
  std::vector<Number> x_;
  bool reached_ = false;
};

// The adapter: raw Ipopt arrays in, Eigen maps to our problem; evaluations cached on new_x.
class DeformationNlp : public Ipopt::TNLP {
 public:
  /// start: the initial self-motion positions (empty: the problem's, its nodes' own configurations)
  DeformationNlp(const ReducedDeformation& problem, DeformationResult& result, bool exact_hessian,
                 const TerminationCondition& stop, Eigen::VectorXd start = {}, double arc_stop_distance = 0.0)
      : problem_(problem), result_(result), start_(std::move(start)), exact_hessian_(exact_hessian), stop_(stop),
        arc_stop_(problem, arc_stop_distance, problem.variables()) {}
  [[nodiscard]] const ArcStop& arc_stop() const { return arc_stop_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = problem_.variables();
    m = 0;
    nnz_jac_g = 0;
    nnz_h_lag = exact_hessian_ ? n * (n + 1) / 2 : 0;  // dense lower triangle
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index, Number*, Number*) override {
    Eigen::VectorXd lo, hi;
    problem_.bounds(lo, hi);
    for (Index i = 0; i < n; ++i) x_l[i] = lo[i], x_u[i] = hi[i];
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    if (init_x) Eigen::Map<Eigen::VectorXd>(x, n) = start_.size() == n ? start_ : problem_.initial();
    return true;
  }
  bool eval_f(Index n, const Number* x, bool new_x, Number& obj_value) override {
    update(n, x, new_x);
    obj_value = f_;
    return std::isfinite(f_);
  }
  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* grad_f) override {
    update(n, x, new_x);
    Eigen::Map<Eigen::VectorXd>(grad_f, n) = g_;
    return g_.allFinite();
  }
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index, const Number*, bool, Index, Index* rows,
              Index* cols, Number* values) override {
    if (!values) {
      Index e = 0;
      for (Index i = 0; i < n; ++i)
        for (Index j = 0; j <= i; ++j) rows[e] = i, cols[e] = j, ++e;
      return true;
    }
    Eigen::MatrixXd H;
    if (!problem_.hessian(Eigen::Map<const Eigen::VectorXd>(x, n), H)) return false;
    Index e = 0;
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j <= i; ++j) values[e++] = obj_factor * H(i, j);
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index, Number, Number, Number, Number, Number, Number, Number, Number,
                             Index, const Ipopt::IpoptData* data, Ipopt::IpoptCalculatedQuantities* cq) override {
    if (arc_stop_.reached(mode, data, cq)) return false;
    return !stop_.should_stop();  // false: Ipopt ends with User_Requested_Stop at this iterate
  }
  bool eval_g(Index, const Number*, bool, Index, Number*) override { return true; }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index*, Index*, Number*) override { return true; }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    result_.u = Eigen::Map<const Eigen::VectorXd>(x, n);
    result_.cost = obj_value;
    result_.converged = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
    result_.stopped_at_arc_bound = status == Ipopt::USER_REQUESTED_STOP && arc_stop_.stopped();
    result_.terminated = status == Ipopt::USER_REQUESTED_STOP && !arc_stop_.stopped();
  }

 private:
  void update(Index n, const Number* x, bool new_x) {
    if (!new_x && evaluated_) return;
    const Eigen::Map<const Eigen::VectorXd> u(x, n);
    f_ = problem_.cost(u, &g_);
    evaluated_ = true;
  }
  const ReducedDeformation& problem_;
  DeformationResult& result_;
  Eigen::VectorXd start_;
  double f_ = 0.0;
  Eigen::VectorXd g_;
  bool evaluated_ = false;
  bool exact_hessian_ = false;
  const TerminationCondition& stop_;
  ArcStop arc_stop_;
};

// The sparse form (sparse_deformation.hpp): [u; M] with the spline equations as constraints, the
// exact banded Hessian of the Lagrangian. Node configurations cached per x.
class SparseDeformationNlp : public Ipopt::TNLP {
 public:
  /// crawl_limit > 0: stop (crawled() true, not terminated) after that many consecutive iterations
  /// whose step needed a regularised Hessian (DeformationForm)
  SparseDeformationNlp(const SparseDeformation& problem, DeformationResult& result, const TerminationCondition& stop,
                       int crawl_limit, const ReducedDeformation& reduced, double arc_stop_distance)
      : problem_(problem), result_(result), stop_(stop), crawl_limit_(crawl_limit),
        arc_stop_(reduced, arc_stop_distance, problem.variables()) {}
  [[nodiscard]] bool crawled() const { return crawled_; }
  [[nodiscard]] const ArcStop& arc_stop() const { return arc_stop_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = problem_.variables();
    m = problem_.constraints();
    nnz_jac_g = static_cast<Index>(problem_.jacobian_rows().size());
    nnz_h_lag = static_cast<Index>(problem_.hessian_rows().size());
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    Eigen::VectorXd lo, hi;
    problem_.bounds(lo, hi);
    for (Index i = 0; i < n; ++i) x_l[i] = lo[i], x_u[i] = hi[i];
    for (Index j = 0; j < m; ++j) g_l[j] = g_u[j] = 0.0;  // the spline equations
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    if (init_x) Eigen::Map<Eigen::VectorXd>(x, n) = problem_.initial();
    return true;
  }
  bool eval_f(Index n, const Number* x, bool new_x, Number& obj_value) override {
    update(n, x, new_x);
    obj_value = problem_.objective(Eigen::Map<const Eigen::VectorXd>(x, n), state_, nullptr);
    return std::isfinite(obj_value);
  }
  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* grad_f) override {
    update(n, x, new_x);
    problem_.objective(Eigen::Map<const Eigen::VectorXd>(x, n), state_, grad_f);
    return Eigen::Map<const Eigen::VectorXd>(grad_f, n).allFinite();
  }
  bool eval_g(Index n, const Number* x, bool new_x, Index m, Number* g) override {
    update(n, x, new_x);
    problem_.constraint_values(Eigen::Map<const Eigen::VectorXd>(x, n), state_, g);
    return Eigen::Map<const Eigen::VectorXd>(g, m).allFinite();
  }
  bool eval_jac_g(Index n, const Number* x, bool new_x, Index, Index nele, Index* rows, Index* cols,
                  Number* values) override {
    if (!values) {
      for (Index e = 0; e < nele; ++e) rows[e] = problem_.jacobian_rows()[static_cast<size_t>(e)], cols[e] = problem_.jacobian_cols()[static_cast<size_t>(e)];
      return true;
    }
    update(n, x, new_x);
    problem_.jacobian_values(state_, values);
    return true;
  }
  bool eval_h(Index n, const Number* x, bool new_x, Number obj_factor, Index, const Number* lambda, bool, Index nele,
              Index* rows, Index* cols, Number* values) override {
    if (!values) {
      for (Index e = 0; e < nele; ++e) rows[e] = problem_.hessian_rows()[static_cast<size_t>(e)], cols[e] = problem_.hessian_cols()[static_cast<size_t>(e)];
      return true;
    }
    update(n, x, new_x);
    problem_.hessian_values(Eigen::Map<const Eigen::VectorXd>(x, n), state_, obj_factor, lambda, values);
    return Eigen::Map<const Eigen::VectorXd>(values, nele).allFinite();
  }
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index, Number, Number, Number, Number, Number, Number regularization_size,
                             Number, Number, Index, const Ipopt::IpoptData* data, Ipopt::IpoptCalculatedQuantities* cq) override {
    regularised_ = regularization_size > 0.0 ? regularised_ + 1 : 0;
    if (crawl_limit_ > 0 && regularised_ >= crawl_limit_) {
      crawled_ = true;
      return false;
    }
    if (arc_stop_.reached(mode, data, cq)) return false;
    return !stop_.should_stop();
  }
  void finalize_solution(Ipopt::SolverReturn status, Index, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    result_.u = Eigen::Map<const Eigen::VectorXd>(x, problem_.self_motion_variables());
    result_.cost = obj_value;
    result_.converged = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
    result_.stopped_at_arc_bound = status == Ipopt::USER_REQUESTED_STOP && !crawled_ && arc_stop_.stopped();
    result_.terminated = status == Ipopt::USER_REQUESTED_STOP && !crawled_ && !arc_stop_.stopped();
  }

 private:
  void update(Index n, const Number* x, bool new_x) {
    if (!new_x && evaluated_) return;
    problem_.nodes(Eigen::Map<const Eigen::VectorXd>(x, n), state_);
    evaluated_ = true;
  }
  const SparseDeformation& problem_;
  DeformationResult& result_;
  const TerminationCondition& stop_;
  int crawl_limit_ = 0, regularised_ = 0;
  bool crawled_ = false;
  ArcStop arc_stop_;
  SparseDeformation::NodeState state_;
  bool evaluated_ = false;
};

}  // namespace

DeformationResult deform_with_ipopt(const ReducedDeformation& problem, const IpoptOptions& options,
                                    const TerminationCondition& stop) {
  const double t0 = ipopt_clock::now();
  DeformationResult result;
  result.cost_initial = problem.cost(problem.initial());
  IpoptOptions o = options;
  o.exact_hessian = o.exact_hessian && problem.separable();  // only where W is separable
  const bool sparse = o.exact_hessian && o.form != DeformationForm::kDense;
  const bool automatic = o.form == DeformationForm::kAuto;
  result.form = sparse ? DeformationForm::kSparse : DeformationForm::kDense;
  IpoptRun run;
  bool crawled = false;
  std::vector<int> arc_bound;  // a solve stopped at an arc bound: the variables there
  if (sparse) {
    SparseDeformation sparse_problem(problem);
    const std::vector<int> groups = sparse_problem.kkt_groups();
    for (IpoptOptions with = o;;) {
      arc_bound.clear();
      auto* raw = new SparseDeformationNlp(sparse_problem, result, stop, automatic ? o.crawl_iterations : 0, problem,
                                           o.arc_stop_distance);
      const Ipopt::SmartPtr<Ipopt::TNLP> nlp = raw;
      run = run_ipopt(nlp, with, "deformation", &groups);
      crawled = raw->crawled();
      if (result.stopped_at_arc_bound) raw->arc_stop().at_bound(result.u, arc_bound);
      if (!run.block_factorisation_failed) break;
      // the block LDL^T did not trust an elimination, or met Ipopt's restoration phase: afresh with MUMPS
      result = DeformationResult{};
      result.cost_initial = problem.cost(problem.initial());
      result.form = DeformationForm::kSparse;
      result.mumps_after_block = true;
      with.linear_solver = LinearSolver::kMumps;
    }
    // the sparse form's iterate satisfies the spline equations to Ipopt's tolerance: the cost is
    // that of the exact spline through its nodes
    if (result.u.size() == problem.variables()) result.cost = problem.cost(result.u);
  } else {
    auto* raw = new DeformationNlp(problem, result, o.exact_hessian, stop, {}, o.arc_stop_distance);
    const Ipopt::SmartPtr<Ipopt::TNLP> nlp = raw;
    run = run_ipopt(nlp, o, "deformation");
    if (result.stopped_at_arc_bound) raw->arc_stop().at_bound(result.u, arc_bound);
  }
  if (crawled) {
    // kAuto: the dense form from the sparse solve's last iterate (see DeformationForm)
    const int sparse_iterations = run.iterations;
    Eigen::VectorXd start;
    if (result.u.size() == problem.variables() && std::isfinite(problem.cost(result.u))) start = result.u;
    result = DeformationResult{};
    result.cost_initial = problem.cost(problem.initial());
    auto* raw = new DeformationNlp(problem, result, o.exact_hessian, stop, std::move(start), o.arc_stop_distance);
    const Ipopt::SmartPtr<Ipopt::TNLP> nlp = raw;
    run = run_ipopt(nlp, o, "deformation");
    arc_bound.clear();
    if (result.stopped_at_arc_bound) raw->arc_stop().at_bound(result.u, arc_bound);
    run.iterations += sparse_iterations;
    result.form = DeformationForm::kDense;
    result.dense_after_sparse = true;
  }
  result.status = run.status;
  result.iterations = run.iterations;
  result.seconds = ipopt_clock::now() - t0;  // the clock Ipopt reads
  if (result.u.size() == problem.variables()) {
    Eigen::VectorXd lo, hi;
    problem.bounds(lo, hi);
    for (int v = 0; v < problem.variables(); ++v)
      if (result.u[v] - lo[v] < 1e-6 || hi[v] - result.u[v] < 1e-6 || std::binary_search(arc_bound.begin(), arc_bound.end(), v))
        result.at_bound.push_back(v);
  }
  return result;
}

}  // namespace bb::deform

namespace bb::deform {

const char* to_string(DeformationForm form) {
  switch (form) {
    case DeformationForm::kAuto: return "auto";
    case DeformationForm::kSparse: return "sparse";
    case DeformationForm::kDense: return "dense";
  }
  return "auto";
}

DeformationForm deformation_form_from_string(const std::string& text, const std::string& key) {
  for (const DeformationForm f : {DeformationForm::kAuto, DeformationForm::kSparse, DeformationForm::kDense})
    if (text == to_string(f)) return f;
  throw InvalidInput(key + ": expected auto, sparse or dense, got '" + text + "'");
}

const char* to_string(LinearSolver solver) { return solver == LinearSolver::kLdl ? "ldl" : "mumps"; }

namespace {
const char* status_text(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "solve_succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "solved_to_acceptable_level";
    case Ipopt::Maximum_Iterations_Exceeded: return "maximum_iterations_exceeded";
    case Ipopt::Restoration_Failed: return "restoration_failed";
    case Ipopt::Error_In_Step_Computation: return "error_in_step_computation";
    case Ipopt::Invalid_Number_Detected: return "invalid_number_detected";
    case Ipopt::User_Requested_Stop: return "user_requested_stop";
    default: return "failed";
  }
}

}  // namespace

IpoptRun run_ipopt(const Ipopt::SmartPtr<Ipopt::TNLP>& nlp, const IpoptOptions& options, const std::string& what,
                   const std::vector<int>* kkt_groups) {
  // MUMPS, Ipopt's linear solver here, is not thread-safe (coin-or/Ipopt#733): one Ipopt solve at
  // a time in the process with it; the toolkit's factorisations keep their state in Ipopt's arrays
  static std::mutex ipopt_mutex;
  mumps_save_estimate::link();  // MUMPS without its save estimate (mumps_save_estimate.hpp)
  // a problem with constraints has saddle-point KKT matrices [H J^T; J 0], which the LDL^T without
  // pivoting factorises unstably (ldl_linear_solver.hpp): the block LDL^T where the problem groups
  // its rows, MUMPS otherwise
  Index n = 0, m = 0, nnz_jac = 0, nnz_h = 0;
  Ipopt::TNLP::IndexStyleEnum style;
  const bool unconstrained = nlp->get_nlp_info(n, m, nnz_jac, nnz_h, style) && m == 0;
  const bool toolkit = options.linear_solver == LinearSolver::kLdl;
  const bool ldl = toolkit && unconstrained;
  const bool block = toolkit && !unconstrained && kkt_groups && static_cast<Index>(kkt_groups->size()) == n + m;
  std::unique_lock lock(ipopt_mutex, std::defer_lock);
  std::optional<BlockKktScope> scope;
  if (ldl || block) install_ldl_linear_solver();
  else lock.lock();
  if (block) scope.emplace(*kkt_groups, options.block_max_growth);
  // One application per thread for the toolkit's factorisations, initialised once (registering
  // Ipopt's options took 3% of ch3_general's solve when every run made its own), and every option
  // this function sets set again before each run, so no run sees another's. An application keeps its
  // last run's algorithm until its next run replaces it, so a MUMPS run gets an application of its
  // own, destroyed while it holds the lock (MUMPS ends its job then); so does a run with output (a
  // print level, the derivative checker's file, which Initialize opens).
  const bool reusable = (ldl || block) && options.print_level == 0 && options.derivative_test_file.empty();
  thread_local Ipopt::SmartPtr<Ipopt::IpoptApplication> reused;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = reusable ? reused : Ipopt::SmartPtr<Ipopt::IpoptApplication>();
  const bool initialise = Ipopt::IsNull(app);
  if (initialise) {  // (an ipopt.opt in the working directory is read here: its options win over the ones set below)
    app = IpoptApplicationFactory();
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetIntegerValue("print_level", options.print_level);
    if (!options.derivative_test_file.empty()) {
      app->Options()->SetStringValue("output_file", options.derivative_test_file);
      app->Options()->SetIntegerValue("file_print_level", 5);
    }
    if (app->Initialize() != Ipopt::Solve_Succeeded) throw InvalidInput(what + ": Ipopt failed to initialise");
    if (reusable) reused = app;
  }
  // the workspaces the analysis asks for are what the factors take (MA27's own estimate is a lower
  // bound, which Ipopt's default factor 5 pads)
  app->Options()->SetStringValue("linear_solver", ldl || block ? "ma27" : "mumps");
  app->Options()->SetNumericValue("ma27_la_init_factor", ldl || block ? 1.0 : 5.0);
  app->Options()->SetNumericValue("ma27_liw_init_factor", ldl || block ? 1.0 : 5.0);
  app->Options()->SetNumericValue("tol", options.tolerance);
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  app->Options()->SetStringValue("hessian_approximation", options.exact_hessian ? "exact" : "limited-memory");
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  if (std::string solver; (ldl || block) && app->Options()->GetStringValue("linear_solver", solver, "") && solver != "ma27")
    throw InvalidInput(what + ": an ipopt.opt in the working directory sets linear_solver " + solver +
                       ", where the toolkit's factorisation runs (deform.linear_solver ldl); remove it or set deform.linear_solver: mumps");
  if (!options.derivative_test_file.empty()) {
    // forward differences with a relative step of 1e-6: truncation ~1e-6 |f''| and rounding
    // ~1e-10 |f| relative to the derivative, both below the tolerance 1e-5
    const bool second = options.exact_hessian && options.derivative_test_second_order;
    app->Options()->SetStringValue("derivative_test", second ? "second-order" : "first-order");
    app->Options()->SetNumericValue("derivative_test_tol", 1e-5);
    app->Options()->SetNumericValue("derivative_test_perturbation", options.derivative_test_perturbation);
  }
  IpoptRun run;
  run.status = status_text(app->OptimizeTNLP(nlp));
  const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
  run.iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : 0;
  if (scope && scope->failed()) {
    run.block_factorisation_failed = true;
    run.block_factorisation_why = scope->why();
  }
  return run;
}

}  // namespace bb::deform
