// Sec. 3.6: a path passing close to a bifurcation point stays in its homotopy class under the
// reduced deformation, because every node moves on its own self-motion path; the full-space method
// started the same way is free to jump (the outcome is recorded, not asserted). Task 1 of Sec. 3.7.2
// (experiments/ch3_task1.yaml) crosses the coregular value |p| = d3 at t_c; after it the class is
// told by the elbow sign (the sign of q2) on the two self-motion manifolds of W-sheet 3.
#include <gtest/gtest.h>

#include <numbers>

#include "deform/full_space_deformation.hpp"
#include "deform/path_deformer.hpp"
#include "instant/bidirectional_planner.hpp"
#include "io/config.hpp"
#include "rikc/forward_map.hpp"
#include "selfmotion/singular_branches.hpp"

namespace bb::deform {
namespace {

TEST(HomotopyGuard, ReducedDeformationKeepsTheClassOfAPathGrazingABifurcation) {
  const io::Config config = io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/ch3_task1.yaml");
  const auto& chain = *config.chain;
  const auto& task = *config.task;
  // t_c: |p(t)| = 7/15 on the straight task line (bisection; |p| decreases monotonically)
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    TaskVector x;
    task.evaluate(mid, x);
    (x.norm() > 7.0 / 15.0 ? lo : hi) = mid;
  }
  const double t_c = 0.5 * (lo + hi);
  TaskVector x_c;
  task.evaluate(t_c, x_c);
  JointVector q_s(3);
  q_s << std::atan2(x_c[1], x_c[0]), 0.0, std::numbers::pi;
  selfmotion::SelfMotionTracer tracer(chain, task.space());
  const auto branches = selfmotion::trace_branches(tracer, x_c, q_s, 2e-3);
  ASSERT_EQ(branches.branches.size(), 2u);
  // the initial path: bi-directionally to a grazing point 2e-3 (arc length) from the bifurcation
  // point on one of the four half-branches, the first the planner reaches, then instantaneous
  const auto start = instant::project_onto_task(chain, task, 0.0, *config.start, config.projection);
  instant::BidirectionalPlanner connect(chain, task, {});
  instant::BidirectionalResult first;
  for (const auto& b : branches.branches)
    for (const double psi : {2e-3, b.length() - 2e-3}) {
      if (first.met) break;
      first = connect.connect(0.0, start.q, t_c, b.configuration(psi));
    }
  ASSERT_TRUE(first.met) << first.message;
  instant::InstantaneousOptions o;
  o.t_start = t_c;
  instant::InstantaneousPlanner planner(chain, task, o);
  const auto second = planner.plan(first.samples.back().q);
  ASSERT_TRUE(second.completed()) << second.message;
  std::vector<instant::PathSample> initial = first.samples;
  initial.insert(initial.end(), second.samples.begin() + 1, second.samples.end());
  const double initial_elbow = initial.back().q[1];
  ASSERT_GT(std::abs(initial_elbow), 1e-3);

  DeformOptions d;
  d.boundary = PathBoundary::kFree;
  d.max_refinements = 0;
  const DeformOutcome reduced = deform_path(chain, task, initial, d);
  EXPECT_TRUE(reduced.converged) << reduced.message;
  EXPECT_GT(reduced.path.back().q[1] * initial_elbow, 0.0) << "the reduced deformation changed the elbow: a class jump";
  EXPECT_LE(reduced.cost, reduced.cost_initial);
  EXPECT_TRUE(reduced.stayed_in_class);

  // the full-space method from the same nodes
  const PathNodes start_nodes = discretise_initial_path(chain, task, initial, d.nodes);
  const std::vector<double>& times = start_nodes.times;
  const Eigen::MatrixXd& Y = start_nodes.configurations;
  const FullSpaceResult full = deform_full_space(chain, d.criterion, task, times, Y, PathBoundary::kFree);
  const bool jumped = full.nodes(full.nodes.rows() - 1, 1) * initial_elbow < 0.0;
  RecordProperty("t_c", std::to_string(t_c));
  RecordProperty("reduced_cost", std::to_string(reduced.cost));
  RecordProperty("full_space_cost", std::to_string(full.cost));
  RecordProperty("full_space_converged", full.converged ? "true" : "false");
  RecordProperty("full_space_status", full.status);
  RecordProperty("full_space_iterations", std::to_string(full.iterations));
  RecordProperty("full_space_jumped_class", jumped ? "true" : "false");
}

}  // namespace
}  // namespace bb::deform
