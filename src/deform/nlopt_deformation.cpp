#include "deform/nlopt_deformation.hpp"

#include <nlopt.h>

#include <chrono>
#include <exception>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace bb::deform {
namespace {

struct Evaluation {
  const ReducedDeformation* problem;
  const TerminationCondition* stop;
  nlopt_opt opt;
  int evaluations = 0;
  Eigen::VectorXd g;
  bool failed = false;  ///< the objective threw (an evaluation outside the model's domain)
};

double objective(unsigned n, const double* x, double* grad, void* data) {
  auto* e = static_cast<Evaluation*>(data);
  ++e->evaluations;
  if (e->stop->should_stop()) nlopt_force_stop(e->opt);
  const Eigen::Map<const Eigen::VectorXd> u(x, n);
  try {  // exception boundary: an exception must not unwind through NLopt's C frames
    if (!grad) return e->problem->cost(u);
    const double f = e->problem->cost(u, &e->g);
    Eigen::Map<Eigen::VectorXd>(grad, n) = e->g;
    return f;
  } catch (const std::exception&) {  // exception boundary: the optimiser stops, the result says failed
    e->failed = true;
    nlopt_force_stop(e->opt);
    return std::numeric_limits<double>::quiet_NaN();
  }
}

const char* status_text(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS: return "success";
    case NLOPT_STOPVAL_REACHED: return "stopval_reached";
    case NLOPT_FTOL_REACHED: return "ftol_reached";
    case NLOPT_XTOL_REACHED: return "xtol_reached";
    case NLOPT_MAXEVAL_REACHED: return "maxeval_reached";
    case NLOPT_MAXTIME_REACHED: return "maxtime_reached";
    case NLOPT_FORCED_STOP: return "forced_stop";
    case NLOPT_ROUNDOFF_LIMITED: return "failed: roundoff limited";
    case NLOPT_OUT_OF_MEMORY: return "failed: out of memory";
    case NLOPT_INVALID_ARGS: return "failed: invalid arguments";
    default: return "failed";
  }
}

}  // namespace

DeformationResult deform_with_nlopt(const ReducedDeformation& problem, Optimizer optimizer, double relative_tolerance,
                                    int max_evaluations, const TerminationCondition& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  const int nv = problem.variables();
  const std::unique_ptr<nlopt_opt_s, decltype(&nlopt_destroy)> opt(
      nlopt_create(optimizer == Optimizer::kNloptSlsqp ? NLOPT_LD_SLSQP : NLOPT_LD_LBFGS, static_cast<unsigned>(nv)),
      &nlopt_destroy);
  Eigen::VectorXd lo, hi;
  problem.bounds(lo, hi);
  nlopt_set_lower_bounds(opt.get(), lo.data());
  nlopt_set_upper_bounds(opt.get(), hi.data());
  Evaluation data{&problem, &stop, opt.get(), 0, {}, false};
  nlopt_set_min_objective(opt.get(), objective, &data);
  nlopt_set_ftol_rel(opt.get(), relative_tolerance);
  nlopt_set_xtol_rel(opt.get(), 1e-10);
  nlopt_set_maxeval(opt.get(), max_evaluations);
  if (stop.has_deadline()) nlopt_set_maxtime(opt.get(), std::max(stop.seconds_left(), 1e-3));
  DeformationResult result;
  result.cost_initial = problem.cost(problem.initial());
  std::vector<double> x(static_cast<size_t>(nv), 0.0);
  double f = result.cost_initial;
  const nlopt_result r = nlopt_optimize(opt.get(), x.data(), &f);
  result.terminated = !data.failed && (r == NLOPT_FORCED_STOP || r == NLOPT_MAXTIME_REACHED);
  result.converged = r > 0 && !result.terminated && !data.failed;
  result.status = data.failed ? "failed: the objective could not be evaluated" : status_text(r);
  result.u = Eigen::Map<Eigen::VectorXd>(x.data(), nv);
  result.cost = problem.cost(result.u);
  result.iterations = data.evaluations;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (int v = 0; v < nv; ++v)
    if (result.u[v] - lo[v] < 1e-6 || hi[v] - result.u[v] < 1e-6) result.at_bound.push_back(v);
  return result;
}

}  // namespace bb::deform
