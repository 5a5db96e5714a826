#include "deform/nlopt_deformation.hpp"

#include <nlopt.hpp>

#include <chrono>


namespace bb::deform {

DeformationResult deform_with_nlopt(const ReducedDeformation& problem, Optimizer optimizer, double relative_tolerance,
                                    int max_evaluations) {
  const auto t0 = std::chrono::steady_clock::now();
  const int nv = problem.variables();
  nlopt::opt opt(optimizer == Optimizer::kNloptSlsqp ? nlopt::LD_SLSQP : nlopt::LD_LBFGS, static_cast<unsigned>(nv));
  Eigen::VectorXd lo, hi;
  problem.bounds(lo, hi);
  opt.set_lower_bounds(std::vector<double>(lo.data(), lo.data() + nv));
  opt.set_upper_bounds(std::vector<double>(hi.data(), hi.data() + nv));
  struct Data {
    const ReducedDeformation* problem;
    int evaluations = 0;
  } data{&problem};
  opt.set_min_objective(
      [](unsigned n, const double* x, double* grad, void* d) {
        auto* state = static_cast<Data*>(d);
        ++state->evaluations;
        const Eigen::Map<const Eigen::VectorXd> u(x, n);
        if (!grad) return state->problem->cost(u);
        Eigen::VectorXd g;
        const double f = state->problem->cost(u, &g);
        Eigen::Map<Eigen::VectorXd>(grad, n) = g;
        return f;
      },
      &data);
  opt.set_ftol_rel(relative_tolerance);
  opt.set_xtol_rel(1e-10);
  opt.set_maxeval(max_evaluations);
  DeformationResult result;
  result.cost_initial = problem.cost(problem.initial());
  std::vector<double> x(static_cast<size_t>(nv), 0.0);
  double f = result.cost_initial;
  try {
    const nlopt::result r = opt.optimize(x, f);
    result.converged = r > 0;
    result.status = r == nlopt::FTOL_REACHED ? "ftol_reached" : r == nlopt::XTOL_REACHED ? "xtol_reached" : "success";
  } catch (const std::exception& e) {
    result.converged = false;
    result.status = std::string("failed: ") + e.what();
  }
  result.u = Eigen::Map<Eigen::VectorXd>(x.data(), nv);
  result.cost = problem.cost(result.u);
  result.iterations = data.evaluations;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (int v = 0; v < nv; ++v)
    if (result.u[v] - lo[v] < 1e-6 || hi[v] - result.u[v] < 1e-6) result.at_bound.push_back(v);
  return result;
}

}  // namespace bb::deform
