// The deformation procedure of Sec. 3.6 end to end: free ends, NLopt against Ipopt, the full-space
// method against the reduced one, and periodic ends on a cyclic task.
#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <sstream>

#include "deform/full_space_deformation.hpp"
#include "deform/nlopt_deformation.hpp"
#include "deform/path_deformer.hpp"
#include "instant/bidirectional_planner.hpp"
#include "io/config.hpp"
#include "rikc/thesis_models.hpp"
#include "arms/planar_3r/four_bar_self_motion.hpp"

namespace bb::deform {
namespace {

constexpr double kPi = std::numbers::pi;

rikc::TaskManipulationPath circle(double turns) {
  return rikc::TaskManipulationPath(rikc::TaskSpace{rikc::TaskKind::kParticlePlanar, false},
                                    std::make_shared<rikc::CircleMotion>(Vector2(0.0, 0.0), 0.7, 0.0, turns), nullptr);
}

JointVector start_configuration() {
  const arms::FourBarSelfMotion analytic(0.4, 1.0 / 3.0, 4.0 / 15.0, Vector2(0.7, 0.0));
  JointVector q(3);
  q = analytic.configuration(0, 1.0);
  return q;
}

// The Ch. 3 arm turning a quarter circle, and the instantaneous path from the start: the initial
// path of most tests here.
struct QuarterTurn {
  rikc::PlanarChain chain = rikc::chapter3_arm();
  rikc::TaskManipulationPath task = circle(0.25);
  instant::InstantaneousResult initial = instant::InstantaneousPlanner(chain, task, {}).plan(start_configuration());
};

TEST(PathDeformer, FreeEndsDeformTheInstantaneousPathAndMeetTheTaskErrorThreshold) {
  const QuarterTurn q;
  const auto& [chain, task, initial] = q;
  ASSERT_TRUE(initial.completed());
  DeformOptions o;
  o.boundary = PathBoundary::kFree;
  const DeformOutcome free_ends = deform_path(chain, task, initial.samples, o);
  EXPECT_TRUE(free_ends.converged) << free_ends.message;
  EXPECT_LE(free_ends.cost, free_ends.cost_initial);
  EXPECT_LE(free_ends.task_error, o.task_error_threshold);
  EXPECT_LT(free_ends.max_task_error, 1e-4);
  o.boundary = PathBoundary::kFixed;
  const DeformOutcome fixed_ends = deform_path(chain, task, initial.samples, o);
  EXPECT_TRUE(fixed_ends.converged);
  EXPECT_LE(free_ends.cost, fixed_ends.cost + 1e-9);  // freeing the ends can only help
  // the instantaneous path minimises the velocity norm pointwise, not the integral with fixed ends:
  // deformation lowers its cost
  EXPECT_LT(fixed_ends.cost, initial.cost);
  RecordProperty("free_cost", std::to_string(free_ends.cost));
  RecordProperty("fixed_cost", std::to_string(fixed_ends.cost));
  RecordProperty("instantaneous_cost", std::to_string(initial.cost));
  RecordProperty("nodes", std::to_string(fixed_ends.nodes));
  RecordProperty("refinements", std::to_string(fixed_ends.refinements));
}

// One fixed end: that end stays where the initial path has it, the other moves, and the cost lies
// between the free and the fixed optimum (each problem relaxes the next).
TEST(PathDeformer, OneFixedEndStaysAndTheOtherMoves) {
  const QuarterTurn q;
  const auto& [chain, task, initial] = q;
  ASSERT_TRUE(initial.completed());
  DeformOptions o;
  double cost[4];
  const PathBoundary order[4] = {PathBoundary::kFree, PathBoundary::kFixedStart, PathBoundary::kFixedEnd, PathBoundary::kFixed};
  for (int i = 0; i < 4; ++i) {
    o.boundary = order[i];
    const DeformOutcome r = deform_path(chain, task, initial.samples, o);
    ASSERT_TRUE(r.converged) << to_string(order[i]) << ": " << r.message;
    cost[i] = r.cost;
    const double start_moved = (r.path.front().q - initial.samples.front().q).norm();
    const double end_moved = (r.path.back().q - initial.samples.back().q).norm();
    EXPECT_EQ(start_moved < 1e-9, holds_end(order[i], 0)) << to_string(order[i]) << " start moved " << start_moved;
    EXPECT_EQ(end_moved < 1e-9, holds_end(order[i], 1)) << to_string(order[i]) << " end moved " << end_moved;
  }
  // optimiser tolerance (relative 1e-8 of Ipopt's) on costs of about 1
  for (const int one_end : {1, 2}) {
    EXPECT_LE(cost[0], cost[one_end] + 1e-7);
    EXPECT_LE(cost[one_end], cost[3] + 1e-7);
  }
}

// Whole node paths from an atlas at the node times (bb.whole_node_paths): no re-centring however
// small s, and the optimum of the plain run (Ipopt's tolerance, relative 1e-6 as below); one trace
// per node's component, the nodes' own configurations as the seeds.
TEST(PathDeformer, WholeNodePathsFromAnAtlasNeedNoRecentring) {
  const QuarterTurn q;
  const auto& [chain, task, initial] = q;
  DeformOptions o;
  o.boundary = PathBoundary::kFixed;
  o.max_refinements = 0;  // (a refinement's nodes lie off the atlas's points: traced +-s)
  const DeformOutcome plain = deform_path(chain, task, initial.samples, o);
  selfmotion::SelfMotionAtlas atlas(chain, task.space(), {.criterion = o.criterion});
  const PathNodes nodes = discretise_initial_path(chain, task, initial.samples, o.nodes);
  for (size_t i = 0; i < nodes.times.size(); ++i) {
    TaskVector x;
    task.evaluate(nodes.times[i], x);
    atlas.add_point(x, {nodes.configurations.row(static_cast<Eigen::Index>(i)).transpose()});
  }
  DeformOptions narrow = o;
  narrow.arc_half_width = 0.02;
  narrow.max_recentrings = 50;
  const DeformOutcome recentred = deform_path(chain, task, initial.samples, narrow);
  narrow.atlas = &atlas;
  const DeformOutcome whole = deform_path(chain, task, initial.samples, narrow);
  ASSERT_TRUE(plain.converged && recentred.converged && whole.converged) << whole.message;
  EXPECT_GT(recentred.recentrings, 0);
  EXPECT_EQ(whole.recentrings, 0);
  EXPECT_NEAR(whole.cost, plain.cost, 1e-6 * plain.cost);
  EXPECT_EQ(atlas.counts().traced, o.nodes);  // a quarter turn's nodes each on a manifold of their own point
  EXPECT_EQ(atlas.counts().unseeded, 0);
  RecordProperty("iterations_whole", whole.iterations);
  RecordProperty("iterations_recentred", recentred.iterations);
}

TEST(PathDeformer, NloptFindsTheSameOptimumAsIpopt) {
  const QuarterTurn q;
  const auto& [chain, task, initial] = q;
  DeformOptions o;
  o.boundary = PathBoundary::kFixed;
  o.max_refinements = 0;
  const DeformOutcome a = deform_path(chain, task, initial.samples, o);
  o.optimizer = Optimizer::kNloptLbfgs;
  const DeformOutcome b = deform_path(chain, task, initial.samples, o);
  EXPECT_TRUE(b.converged) << b.message;
  EXPECT_NEAR(a.cost, b.cost, 1e-6 * a.cost);  // both stop at their tolerance on the same smooth problem
}

// A prescribed arc length s smaller than the optimal deformation forces re-centring; too few nodes
// for the task-error threshold force refinement; required times become nodes. Each reaches the
// optimum of the plain run.
TEST(PathDeformer, RecentresRefinesAndKeepsRequiredNodes) {
  const QuarterTurn q;
  const auto& [chain, task, initial] = q;
  DeformOptions o;
  o.boundary = PathBoundary::kFixed;
  const DeformOutcome plain = deform_path(chain, task, initial.samples, o);
  DeformOptions narrow = o;
  narrow.arc_half_width = 0.02;
  narrow.max_recentrings = 50;
  const DeformOutcome recentred = deform_path(chain, task, initial.samples, narrow);
  EXPECT_GT(recentred.recentrings, 0);
  EXPECT_NEAR(recentred.cost, plain.cost, 1e-6 * plain.cost);
  // the rounds that touch +-s stop as soon as an iterate comes within recentre_within of it: the
  // same optimum (Ipopt's tolerance, relative 1e-6 as above), in fewer iterations than rounds that
  // converge onto the bound first (recentre_within 0)
  DeformOptions converging = narrow;
  converging.recentre_within = 0.0;
  const DeformOutcome converged_first = deform_path(chain, task, initial.samples, converging);
  EXPECT_GT(converged_first.recentrings, 0);
  EXPECT_NEAR(converged_first.cost, plain.cost, 1e-6 * plain.cost);
  EXPECT_TRUE(recentred.converged && converged_first.converged);
  EXPECT_LT(recentred.iterations, converged_first.iterations);
  RecordProperty("iterations_recentring_early", recentred.iterations);
  RecordProperty("iterations_converging_first", converged_first.iterations);
  DeformOptions coarse = o;
  coarse.nodes = 4;
  coarse.task_error_threshold = 1e-12;
  const DeformOutcome refined = deform_path(chain, task, initial.samples, coarse);
  EXPECT_GT(refined.refinements, 0);
  EXPECT_GT(refined.nodes, 4);
  EXPECT_LE(refined.task_error, 1e-12);
  DeformOptions required = o;
  required.required_times = {0.333, 0.517};
  const DeformOutcome with_nodes = deform_path(chain, task, initial.samples, required);
  int found = 0;
  for (const auto& n : with_nodes.node_configurations)
    if (std::abs(n.t - 0.333) < 1e-15 || std::abs(n.t - 0.517) < 1e-15) ++found;
  EXPECT_EQ(found, 2);
}

// The full-space method on the same spline, nodes and cost reaches the same optimum from the same
// initial nodes, with every node on the task (constraints to 1e-8).
TEST(FullSpaceDeformation, AgreesWithTheReducedMethodInsideOneWSheet) {
  const QuarterTurn q;
  const auto& [chain, task, initial] = q;
  DeformOptions o;
  o.boundary = PathBoundary::kFixed;
  o.max_refinements = 0;
  const DeformOutcome reduced = deform_path(chain, task, initial.samples, o);
  // start from the initial path's nodes (the reduced method's starting point)
  const PathNodes start_nodes = discretise_initial_path(chain, task, initial.samples, o.nodes);
  const std::vector<double>& times = start_nodes.times;
  const Eigen::MatrixXd& Y = start_nodes.configurations;
  ASSERT_EQ(static_cast<int>(times.size()), reduced.nodes);
  const FullSpaceResult full = deform_full_space(chain, o.criterion, task, times, Y, PathBoundary::kFixed);
  EXPECT_TRUE(full.converged) << full.status;
  EXPECT_LT(full.max_constraint_violation, 1e-8);
  EXPECT_NEAR(full.cost, reduced.cost, 1e-5 * reduced.cost);
  RecordProperty("reduced_seconds", std::to_string(reduced.seconds));
  RecordProperty("full_space_seconds", std::to_string(full.seconds));
  RecordProperty("reduced_iterations", std::to_string(reduced.iterations));
  RecordProperty("full_space_iterations", std::to_string(full.iterations));
}

// Periodic ends on a cyclic task (a full turn of the tip around the base): an initial cyclic path
// from the bi-directional planner (the start, and the start with q1 one turn on) deforms into a
// smooth cyclic path whose angles end one turn from where they started.
TEST(PathDeformer, PeriodicEndsOnACyclicTask) {
  const rikc::PlanarChain chain = rikc::chapter3_arm();
  const auto task = circle(1.0);
  const JointVector q0 = start_configuration();
  JointVector q1 = q0;
  q1[0] += 2 * kPi;
  instant::BidirectionalPlanner connect(chain, task, {});
  const auto initial = connect.connect(0.0, q0, 1.0, q1);
  ASSERT_TRUE(initial.met) << initial.message;
  DeformOptions o;
  o.boundary = PathBoundary::kPeriodic;
  o.nodes = 25;
  const DeformOutcome r = deform_path(chain, task, initial.samples, o);
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LE(r.cost, r.cost_initial);
  const auto& first = r.path.front();
  const auto& last = r.path.back();
  EXPECT_NEAR(last.q[0] - first.q[0], 2 * kPi, 1e-9);
  EXPECT_NEAR(last.q[1], first.q[1], 1e-9);
  EXPECT_NEAR(last.q[2], first.q[2], 1e-9);
  EXPECT_NEAR(last.cost_rate, first.cost_rate, 1e-6 * std::max(1.0, first.cost_rate));  // equal end slopes
  EXPECT_LE(r.task_error, o.task_error_threshold);
  RecordProperty("periodic_cost", std::to_string(r.cost));
  RecordProperty("periodic_initial_cost", std::to_string(r.cost_initial));
}

}  // namespace
}  // namespace bb::deform

namespace bb::deform {
namespace {

// The 3R-VSA crank of Sec. 4.6 (gamma = 2), periodic ends: the bi-directional planner closes a
// cyclic initial path from the start configuration back to itself, and the deformation makes it a
// smooth locally optimal cyclic path, compliances included (W depends on q here, (4.20)).
TEST(PathDeformer, PeriodicCrankOfTheThreeRVsa) {
  const io::Config config = io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/ch4_crank_gamma2.yaml");
  const auto& chain = *config.chain;
  const auto& task = *config.task;
  const auto start = instant::project_onto_task(chain, task, 0.0, *config.start, config.projection);
  instant::BidirectionalPlanner connect(chain, task, {});
  const auto initial = connect.connect(0.0, start.q, 1.0, start.q);
  ASSERT_TRUE(initial.met) << initial.message;
  DeformOptions o;
  o.boundary = PathBoundary::kPeriodic;
  o.nodes = 25;
  o.arc_half_width = 0.5;
  const DeformOutcome r = deform_path(chain, task, initial.samples, o);
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LE(r.cost, r.cost_initial);
  EXPECT_LT((r.path.back().q - r.path.front().q).norm(), 1e-9);
  EXPECT_LE(r.task_error, o.task_error_threshold);
  for (const auto& s : r.path)
    for (int i = 3; i < 6; ++i) EXPECT_GT(s.q[i], 0.001 - 1e-9);
  RecordProperty("crank_periodic_cost", std::to_string(r.cost));
  RecordProperty("crank_periodic_initial_cost", std::to_string(r.cost_initial));
  RecordProperty("crank_nodes", std::to_string(r.nodes));
}

}  // namespace
}  // namespace bb::deform

namespace bb::deform {
namespace {

// Ipopt's own derivative checker on both NLPs, relative tolerance 1e-5 against its forward
// differences: the reduced problem's gradient (its exact Hessian is piecewise continuous, the
// self-motion spline being C^1, and is checked by central differences away from the samples in
// ReducedDeformation.ExactHessianMatchesDifferencesOfTheGradient), and the full-space problem's
// gradient, constraint Jacobian and exact Lagrangian Hessian.
bool checker_passed(const std::string& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string log = ss.str();
  return log.find("No errors detected by derivative checker") != std::string::npos;
}

TEST(IpoptDerivativeChecker, ReducedAndFullSpaceProblems) {
  const QuarterTurn q;
  const auto& [chain, task, initial] = q;
  DeformOptions o;
  o.boundary = PathBoundary::kFixed;
  o.max_refinements = 0;
  o.max_recentrings = 0;
  o.nodes = 7;
  o.ipopt.max_iterations = 0;
  const std::string reduced_log = ::testing::TempDir() + "/bbplan_reduced_derivatives.txt";
  o.ipopt.derivative_test_file = reduced_log;
  o.ipopt.derivative_test_second_order = false;
  o.ipopt.form = DeformationForm::kDense;
  (void)deform_path(chain, task, initial.samples, o);
  EXPECT_TRUE(checker_passed(reduced_log)) << "see " << reduced_log;
  // the sparse form: gradient and the spline equations' Jacobian (its Hessian, piecewise
  // continuous like the reduced one's and checked at u = 0, on a sample of every self-motion path,
  // is checked by central differences between samples in SparseDeformation.DerivativesMatch...).
  // The Jacobian holds R dy/du with R ~ 6 / h_knot ~ 36: forward differences at 1e-6 err by
  // h/2 |R d^2y/du^2| ~ 2e-5 relative, so the step is 1e-8 (truncation ~2e-7, rounding ~1e-7)
  const std::string sparse_log = ::testing::TempDir() + "/bbplan_sparse_derivatives.txt";
  o.ipopt.derivative_test_file = sparse_log;
  o.ipopt.derivative_test_perturbation = 1e-8;
  o.ipopt.form = DeformationForm::kSparse;
  (void)deform_path(chain, task, initial.samples, o);
  EXPECT_TRUE(checker_passed(sparse_log)) << "see " << sparse_log;
  const PathNodes start = discretise_initial_path(chain, task, initial.samples, o.nodes);
  const std::vector<double>& times = start.times;
  const Eigen::MatrixXd& Y = start.configurations;
  IpoptOptions full_options;
  full_options.max_iterations = 0;
  full_options.derivative_test_file = ::testing::TempDir() + "/bbplan_full_space_derivatives.txt";
  (void)deform_full_space(chain, o.criterion, task, times, Y, PathBoundary::kFree, {}, full_options);
  EXPECT_TRUE(checker_passed(full_options.derivative_test_file)) << "see " << full_options.derivative_test_file;
}

}  // namespace
}  // namespace bb::deform
