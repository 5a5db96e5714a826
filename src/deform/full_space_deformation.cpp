#include "deform/full_space_deformation.hpp"

#include <IpTNLP.hpp>
#include <chrono>
#include <cmath>

#include "deform/ipopt_run.hpp"
#include "rikc/forward_map.hpp"

namespace bb::deform {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class FullSpaceNlp : public Ipopt::TNLP {
 public:
  FullSpaceNlp(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task, const PathCost& cost,
               std::vector<double> times, const Eigen::MatrixXd& Y0, PathBoundary boundary, Eigen::VectorXd shift,
               FullSpaceResult& result)
      : chain_(chain), task_(task), cost_(cost), times_(std::move(times)), Y0_(Y0), boundary_(boundary),
        shift_(std::move(shift)), result_(result) {
    // The exact Lagrangian Hessian for rigid arms with a separable W: the cost couples one
    // coordinate across all nodes, the constraints all coordinates of one node.
    std::vector<Eigen::MatrixXd> blocks;
    exact_ = !chain_.has_vsa() && cost_.hessian(Y0_, shift_, blocks);
    if (!exact_) return;
    const Index k = static_cast<Index>(Y0_.rows()), nq = static_cast<Index>(Y0_.cols()), N = k * nq;
    slot_ = Eigen::MatrixXi::Constant(N, N, -1);
    auto add = [&](Index r, Index c) {
      if (r < c) std::swap(r, c);
      if (slot_(r, c) < 0) slot_(r, c) = static_cast<int>(entries_.size()), entries_.push_back({r, c});
    };
    for (Index c = 0; c < nq; ++c)
      for (Index i = 0; i < k; ++i)
        for (Index j = 0; j <= i; ++j) add(i * nq + c, j * nq + c);
    for (Index i = 0; i < k; ++i)
      for (Index a = 0; a < nq; ++a)
        for (Index b = 0; b <= a; ++b) add(i * nq + a, i * nq + b);
  }
  [[nodiscard]] bool exact() const { return exact_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = static_cast<Index>(Y0_.size());
    m = static_cast<Index>(Y0_.rows()) * task_.space().dim();
    nnz_jac_g = static_cast<Index>(Y0_.rows()) * task_.space().dim() * static_cast<Index>(Y0_.cols());
    nnz_h_lag = static_cast<Index>(entries_.size());
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    const Index k = static_cast<Index>(Y0_.rows()), nq = static_cast<Index>(Y0_.cols());
    for (Index i = 0; i < k; ++i)
      for (Index c = 0; c < nq; ++c) {
        const Index v = i * nq + c;
        const bool fixed = (i == 0 && holds_end(boundary_, 0)) || (i == k - 1 && holds_end(boundary_, 1));
        x_l[v] = fixed ? Y0_(i, c) : std::max(chain_.lower_limit(static_cast<int>(c)), -1e19);
        x_u[v] = fixed ? Y0_(i, c) : std::min(chain_.upper_limit(static_cast<int>(c)), 1e19);
      }
    for (Index j = 0; j < m; ++j) g_l[j] = g_u[j] = 0.0;
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    if (init_x) Eigen::Map<Eigen::VectorXd>(x, n) = rows_to_vector(Y0_);
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& obj) override {
    obj = cost_.evaluate(vector_to_rows(x, n), shift_);
    return std::isfinite(obj);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    Eigen::MatrixXd dY;
    cost_.evaluate(vector_to_rows(x, n), shift_, &dY);
    Eigen::Map<Eigen::VectorXd>(grad, n) = rows_to_vector(dY);
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index, Number* g) override {
    const Eigen::MatrixXd Y = vector_to_rows(x, n);
    const int md = task_.space().dim();
    TaskVector f, xt, e;
    for (Index i = 0; i < Y.rows(); ++i) {
      rikc::forward_map(chain_, task_.space(), Y.row(i).transpose(), f);
      task_.evaluate(times_[static_cast<size_t>(i)], xt);
      rikc::task_difference(task_.space(), f, xt, e);
      for (int r = 0; r < md; ++r) g[i * md + r] = e[r];
    }
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index, Index, Index* rows, Index* cols, Number* values) override {
    const Index k = static_cast<Index>(Y0_.rows()), nq = static_cast<Index>(Y0_.cols());
    const int md = task_.space().dim();
    if (!values) {  // block diagonal: node i's m rows depend on its n coordinates
      Index e = 0;
      for (Index i = 0; i < k; ++i)
        for (int r = 0; r < md; ++r)
          for (Index c = 0; c < nq; ++c) rows[e] = i * md + r, cols[e] = i * nq + c, ++e;
      return true;
    }
    const Eigen::MatrixXd Y = vector_to_rows(x, n);
    TaskVector f;
    TaskJacobian J;
    Index e = 0;
    for (Index i = 0; i < k; ++i) {
      rikc::forward_map(chain_, task_.space(), Y.row(i).transpose(), f, &J);
      for (int r = 0; r < md; ++r)
        for (Index c = 0; c < nq; ++c) values[e++] = J(r, c);
    }
    return true;
  }
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool, Index, Index* rows,
              Index* cols, Number* values) override {
    if (!values) {
      for (size_t e = 0; e < entries_.size(); ++e) rows[e] = entries_[e].first, cols[e] = entries_[e].second;
      return true;
    }
    const Index k = static_cast<Index>(Y0_.rows()), nq = static_cast<Index>(Y0_.cols());
    std::fill(values, values + entries_.size(), 0.0);
    const Eigen::MatrixXd Y = vector_to_rows(x, n);
    std::vector<Eigen::MatrixXd> blocks;
    if (!cost_.hessian(Y, shift_, blocks)) return false;
    for (Index c = 0; c < nq; ++c)
      for (Index i = 0; i < k; ++i)
        for (Index j = 0; j <= i; ++j) values[slot_(i * nq + c, j * nq + c)] += obj_factor * blocks[static_cast<size_t>(c)](i, j);
    // constraint curvature: d^2 p / dq_a dq_b = -r_max(a, b) (the position rows; psi is linear)
    const int md = task_.space().dim();
    for (Index i = 0; i < k; ++i) {
      const rikc::ChainGeometry g = rikc::chain_geometry(chain_, Y.row(i).transpose());
      for (Index a = 0; a < nq; ++a)
        for (Index b = 0; b <= a; ++b) {
          const Eigen::Index r = std::max(a, b);
          values[slot_(i * nq + a, i * nq + b)] -= lambda[i * md] * g.r(0, r) + lambda[i * md + 1] * g.r(1, r);
        }
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*, const Number*, Index m,
                         const Number* g, const Number*, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    result_.nodes = vector_to_rows(x, n);
    result_.cost = obj;
    result_.converged = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
    for (Index j = 0; j < m; ++j) result_.max_constraint_violation = std::max(result_.max_constraint_violation, std::abs(g[j]));
  }

 private:
  Eigen::MatrixXd vector_to_rows(const Number* x, Index n) const {
    (void)n;
    Eigen::MatrixXd Y(Y0_.rows(), Y0_.cols());
    for (Index i = 0; i < Y.rows(); ++i)
      for (Index c = 0; c < Y.cols(); ++c) Y(i, c) = x[i * Y.cols() + c];
    return Y;
  }
  static Eigen::VectorXd rows_to_vector(const Eigen::MatrixXd& Y) {
    Eigen::VectorXd v(Y.size());
    for (Index i = 0; i < Y.rows(); ++i)
      for (Index c = 0; c < Y.cols(); ++c) v[i * Y.cols() + c] = Y(i, c);
    return v;
  }
  const rikc::PlanarChain& chain_;
  const rikc::TaskManipulationPath& task_;
  const PathCost& cost_;
  std::vector<double> times_;
  Eigen::MatrixXd Y0_;
  PathBoundary boundary_;
  Eigen::VectorXd shift_;
  FullSpaceResult& result_;
  bool exact_ = false;
  Eigen::MatrixXi slot_;                           // (row, col) of the lower triangle -> entry
  std::vector<std::pair<Index, Index>> entries_;  // the sparsity structure
};

}  // namespace

FullSpaceResult deform_full_space(const rikc::PlanarChain& chain, rikc::Criterion criterion,
                                  const rikc::TaskManipulationPath& task, std::vector<double> times,
                                  const Eigen::MatrixXd& initial_nodes, PathBoundary boundary, Eigen::VectorXd shift,
                                  const IpoptOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const JointPathSpline spline(times, boundary == PathBoundary::kPeriodic ? SplineEnds::kPeriodic : SplineEnds::kNotAKnot);
  if (initial_nodes.rows() != spline.independent_nodes() || initial_nodes.cols() != chain.joint_coordinates())
    throw InvalidInput("full-space deformation: expected " + std::to_string(spline.independent_nodes()) + " x " +
                       std::to_string(chain.joint_coordinates()) + " initial nodes");
  const PathCost cost(chain, criterion, spline);
  if (shift.size() != chain.joint_coordinates()) shift = Eigen::VectorXd::Zero(chain.joint_coordinates());
  FullSpaceResult result;
  result.cost_initial = cost.evaluate(initial_nodes, shift);
  auto* full = new FullSpaceNlp(chain, task, cost, std::move(times), initial_nodes, boundary, shift, result);
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = full;
  IpoptOptions o = options;
  o.exact_hessian = o.exact_hessian && full->exact();  // rigid arms with a separable W; limited-memory otherwise
  const IpoptRun run = run_ipopt(nlp, o, "full-space deformation");
  result.status = run.status;
  result.iterations = run.iterations;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace bb::deform
