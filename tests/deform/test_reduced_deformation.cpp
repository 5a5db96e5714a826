// The reduced deformation (3.13): its exact gradient, and the Ipopt optimum inside one W-sheet of
// the Ch. 3 arm against a brute-force reference (dynamic programming over a dense
// (t, self-motion parameter) grid of the same homotopy class).
#include <gtest/gtest.h>

#include <numbers>

#include "deform/ipopt_deformation.hpp"
#include "instant/instantaneous_planner.hpp"
#include "instant/start_projection.hpp"
#include "rikc/forward_map.hpp"
#include "rikc/thesis_models.hpp"
#include "arms/planar_3r/four_bar_self_motion.hpp"
#include "selfmotion/self_motion_tracer.hpp"

namespace bb::deform {
namespace {

constexpr double kPi = std::numbers::pi;

// A quarter turn of the tip around the base at r = 0.7: W-sheet 4 throughout (one closed manifold).
rikc::TaskManipulationPath quarter_turn() {
  return rikc::TaskManipulationPath(rikc::TaskSpace{rikc::TaskKind::kParticlePlanar, false},
                                    std::make_shared<rikc::CircleMotion>(Vector2(0.0, 0.0), 0.7, 0.0, 0.25), nullptr);
}

struct QuarterTurnCase {
  rikc::PlanarChain chain = rikc::chapter3_arm();
  rikc::TaskManipulationPath task = quarter_turn();
  instant::InstantaneousResult initial;
};

QuarterTurnCase make_setup() {
  QuarterTurnCase s;
  const arms::FourBarSelfMotion analytic(0.4, 1.0 / 3.0, 4.0 / 15.0, Vector2(0.7, 0.0));
  JointVector q0(3);
  q0 = analytic.configuration(0, 1.0);
  instant::InstantaneousPlanner planner(s.chain, s.task, {});
  s.initial = planner.plan(q0);
  return s;
}

// The initial path's configuration at time t, on the task exactly.
JointVector on_initial_path(const QuarterTurnCase& s, double t) {
  const auto& samples = s.initial.samples;
  size_t i = 1;
  while (i + 1 < samples.size() && samples[i].t < t) ++i;
  const double a = (t - samples[i - 1].t) / (samples[i].t - samples[i - 1].t);
  const JointVector guess = (1 - a) * samples[i - 1].q + a * samples[i].q;
  TaskVector x;
  s.task.evaluate(t, x);
  const auto p = instant::project_onto_task_point(s.chain, s.task.space(), x, guess, {.tolerance = 1e-2});
  EXPECT_TRUE(p.ok()) << p.message;
  return p.q;
}

ReducedDeformation make_problem(const QuarterTurnCase& s, int k, PathBoundary boundary, double arc) {
  selfmotion::SelfMotionTracer tracer(s.chain, s.task.space(), {.max_arc_length = arc});
  std::vector<double> times;
  std::vector<selfmotion::SelfMotionPath> paths;
  for (int i = 0; i < k; ++i) {
    const double t = static_cast<double>(i) / (k - 1);
    times.push_back(t);
    TaskVector x;
    s.task.evaluate(t, x);
    paths.push_back(tracer.trace(x, i == 0 ? s.initial.samples.front().q : i == k - 1 ? s.initial.samples.back().q
                                                                                        : on_initial_path(s, t)));
  }
  return ReducedDeformation(s.chain, rikc::Criterion::kActuatorVelocity, times, std::move(paths), boundary);
}

TEST(ReducedDeformation, GradientMatchesFiniteDifferences) {
  const QuarterTurnCase s = make_setup();
  ASSERT_TRUE(s.initial.completed());
  for (auto boundary : {PathBoundary::kFree, PathBoundary::kFixed}) {
    const ReducedDeformation problem = make_problem(s, 9, boundary, 1.0);
    Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(problem.variables(), -0.3, 0.4), grad;
    problem.cost(u, &grad);
    for (int v = 0; v < problem.variables(); ++v) {
      Eigen::VectorXd p = u, m = u;
      p[v] += 1e-6;
      m[v] -= 1e-6;
      const double fd = (problem.cost(p) - problem.cost(m)) / 2e-6;
      // the node's spline q(psi) is C^1: its derivative is exact, the second difference sees the
      // spline's own O(h^2) error in dq/dpsi (h = 0.05): 1e-6 absolute covers it
      EXPECT_NEAR(grad[v], fd, 1e-6 * std::max(1.0, std::abs(fd))) << to_string(boundary) << " variable " << v;
    }
  }
}

// Brute force: at 41 times the closed self-motion of each task point sampled at 3000 points
// (psi = 0 at the initial path), the best sequence by dynamic programming over steps of at most a
// tenth of a turn, the cost of a step 1/2 dq^T W dq / dt. Its error: grid snapping, about
// N^2 (L / 3000)^2 / 8 ~ 2e-3 absolute, and the time discretisation, O(dt^2) relative.
double dynamic_programming_cost(const QuarterTurnCase& s) {
  const int nt = 40, np = 3000, window = 300;
  selfmotion::SelfMotionTracer tracer(s.chain, s.task.space());
  std::vector<std::vector<JointVector>> grid(nt + 1);
  for (int i = 0; i <= nt; ++i) {
    const double t = static_cast<double>(i) / nt;
    TaskVector x;
    s.task.evaluate(t, x);
    const JointVector q = i == 0 ? s.initial.samples.front().q : i == nt ? s.initial.samples.back().q : on_initial_path(s, t);
    const selfmotion::SelfMotionPath loop = tracer.trace(x, q);
    EXPECT_TRUE(loop.closed());
    for (int j = 0; j < np; ++j) grid[static_cast<size_t>(i)].push_back(loop.configuration(loop.length() * j / np));
  }
  // consistent orientation: flip a loop whose first step points away from the previous loop's
  for (int i = 1; i <= nt; ++i) {
    auto& g = grid[static_cast<size_t>(i)];
    const auto& prev = grid[static_cast<size_t>(i - 1)];
    const double forward = (g[1] - prev[1]).norm(), backward = (g[np - 1] - prev[1]).norm();
    if (backward < forward) std::reverse(g.begin() + 1, g.end());
  }
  const Eigen::Vector3d w(1.0, 0.36, std::pow(4.0 / 15.0, 2));
  const double dt = 1.0 / nt;
  std::vector<double> V(np, 1e300), next(np);
  V[0] = 0.0;  // fixed start: psi = 0 at t = 0
  for (int i = 0; i < nt; ++i) {
    std::fill(next.begin(), next.end(), 1e300);
    for (int a = 0; a < np; ++a) {
      if (V[static_cast<size_t>(a)] >= 1e299) continue;
      for (int d = -window; d <= window; ++d) {
        const int b = ((a + d) % np + np) % np;
        const JointVector dq = selfmotion::wrapped_difference(grid[static_cast<size_t>(i + 1)][static_cast<size_t>(b)],
                                                              grid[static_cast<size_t>(i)][static_cast<size_t>(a)], 3);
        const double c = V[static_cast<size_t>(a)] + 0.5 * dq.cwiseProduct(dq).dot(w) / dt;
        if (c < next[static_cast<size_t>(b)]) next[static_cast<size_t>(b)] = c;
      }
    }
    V.swap(next);
  }
  return V[0];  // fixed end: psi = 0 at t = 1
}

TEST(ReducedDeformation, FixedEndOptimumInOneWSheetMatchesDynamicProgramming) {
  const QuarterTurnCase s = make_setup();
  ASSERT_TRUE(s.initial.completed());
  const ReducedDeformation problem = make_problem(s, 21, PathBoundary::kFixed, 1.5);
  const DeformationResult r = deform_with_ipopt(problem);
  ASSERT_TRUE(r.converged) << r.status;
  EXPECT_TRUE(r.at_bound.empty());
  EXPECT_LE(r.cost, r.cost_initial + 1e-12);
  const double reference = dynamic_programming_cost(s);
  RecordProperty("deformed_cost", std::to_string(r.cost));
  RecordProperty("dynamic_programming_cost", std::to_string(reference));
  RecordProperty("initial_cost", std::to_string(r.cost_initial));
  RecordProperty("ipopt_iterations", std::to_string(r.iterations));
  RecordProperty("ipopt_seconds", std::to_string(r.seconds));
  EXPECT_NEAR(r.cost, reference, 0.005 * reference) << "deformed " << r.cost << ", dynamic programming " << reference
                                                    << ", initial " << r.cost_initial;
}

}  // namespace
}  // namespace bb::deform

namespace bb::deform {
namespace {

// The exact Hessian of the reduced problem against central differences of its exact gradient.
// The self-motion spline is C^1 (its second derivative jumps at the samples), so the comparison
// is made away from sample points (random u) with h = 1e-6; the bound 1e-5 relative covers the
// O(h^2) difference error and the jumps h away.
TEST(ReducedDeformation, ExactHessianMatchesDifferencesOfTheGradient) {
  const QuarterTurnCase s = make_setup();
  const ReducedDeformation problem = make_problem(s, 9, PathBoundary::kFree, 1.0);
  Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(problem.variables(), -0.2137, 0.3311);
  Eigen::MatrixXd H;
  ASSERT_TRUE(problem.hessian(u, H));
  double worst = 0.0, scale = 0.0;
  for (int v = 0; v < problem.variables(); ++v) {
    Eigen::VectorXd p = u, m = u, gp, gm;
    p[v] += 1e-6;
    m[v] -= 1e-6;
    problem.cost(p, &gp);
    problem.cost(m, &gm);
    const Eigen::VectorXd fd = (gp - gm) / 2e-6;
    worst = std::max(worst, (H.col(v) - fd).cwiseAbs().maxCoeff());
    scale = std::max(scale, fd.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-5 * std::max(1.0, scale));
  EXPECT_LT((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, scale));
  // and Ipopt with it reaches the quasi-Newton optimum
  const ReducedDeformation fixed = make_problem(s, 21, PathBoundary::kFixed, 1.5);
  IpoptOptions limited, exact;
  limited.exact_hessian = false;
  exact.exact_hessian = true;
  const DeformationResult a = deform_with_ipopt(fixed, limited), b = deform_with_ipopt(fixed, exact);
  EXPECT_TRUE(b.converged) << b.status;
  EXPECT_NEAR(a.cost, b.cost, 1e-8 * a.cost);
  RecordProperty("iterations_limited_memory", std::to_string(a.iterations));
  RecordProperty("iterations_exact", std::to_string(b.iterations));
  RecordProperty("seconds_limited_memory", std::to_string(a.seconds));
  RecordProperty("seconds_exact", std::to_string(b.seconds));
}

}  // namespace
}  // namespace bb::deform
