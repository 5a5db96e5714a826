// The bb-algorithm (Sec. 3.3) on the small tasks of Sec. 3.7.2.
#include <gtest/gtest.h>

#include <cstdio>

#include "bb/bb_solver.hpp"
#include "io/config.hpp"
#include "roadmap/planar_three_r_bifurcations.hpp"

namespace bb::global {
namespace {

io::Config load(const std::string& name) {
  return io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/" + name + ".yaml");
}

TEST(BbSolver, TaskTwo) {
  const auto config = load("ch3_task2");
  const roadmap::PlanarThreeRBifurcations model(*config.chain, config.task->space());
  BbOptions o;
  o.deform = config.deform;
  o.deform.criterion = config.planner.criterion;
  o.initial_paths_per_class = 4;
  o.cull = false;
  o.progress = true;
  const BbResult r = solve(*config.chain, *config.task, model, o);
  std::printf("best %.6f route %s classes %lu promising %lu deformed %ld failures %ld left %ld gap %.4g\n", r.best_cost,
              r.best_route.c_str(), (unsigned long)r.homotopy_classes, (unsigned long)r.promising_classes, r.deformed_classes,
              r.initial_path_failures, r.left_class, r.gap);
  for (const auto& s : r.subtasks)
    std::printf("  %s [%.3f %.3f] classes %d seeded %d optimum %d optima %d best %.5f\n", s.label.c_str(), s.t0, s.t1, s.classes,
                s.seeded, s.with_optimum, s.optima, s.best);
  for (const auto& l : r.local_optima) std::printf("  optimum %.6f (lb %.6f) %s\n", l.cost, l.lower_bound, l.route.c_str());
  std::printf("stats attempts %ld seeds %ld cycles %ld deformations %ld left %ld nc %ld; seconds %.2f %.2f %.2f %.2f %.2f total %.2f\n",
              r.subtask_stats.attempts, r.subtask_stats.seeds, r.subtask_stats.cycles, r.subtask_stats.deformations,
              r.subtask_stats.left_class, r.subtask_stats.not_converged, r.seconds.roadmap, r.seconds.seeds,
              r.seconds.subtask_deformation, r.seconds.join, r.seconds.deformation, r.seconds.total);
}

}  // namespace
}  // namespace bb::global
namespace bb::global {
TEST(BbDebug, SubtaskOptima) {
  const auto config = io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/ch3_task2.yaml");
  const roadmap::PlanarThreeRBifurcations model(*config.chain, config.task->space());
  const auto rm = roadmap::build_roadmap(*config.chain, *config.task, model);
  GlobalProblem p(*config.chain, *config.task, model, rm, config.planner.criterion);
  SubtaskSearchOptions so;
  SubtaskSearchStats st;
  for (int k = 0; k < 3; ++k) {
    auto cls = seed_subtask(p, k, so, st);
    deform_subtask(p, k, cls, so, config.deform, st);
    for (const auto& c : cls) {
      std::printf("k %d class %d->%d (%d,%d) edge %d seeds %zu:", k, c.key.from, c.key.to, c.key.crossings[0], c.key.crossings[1],
                  c.key.edge_number, c.seeds.size());
      for (const auto& o : c.optima) std::printf(" %.8f", o.cost);
      std::printf("\n");
    }
  }
}
}  // namespace bb::global
