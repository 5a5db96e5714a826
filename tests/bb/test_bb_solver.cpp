// The bb-algorithm (Sec. 3.3) on the small tasks of Sec. 3.7.2.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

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
  const auto config = io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/ch3_general.yaml");
  const roadmap::PlanarThreeRBifurcations model(*config.chain, config.task->space());
  const auto rm = roadmap::build_roadmap(*config.chain, *config.task, model);
  GlobalProblem p(*config.chain, *config.task, model, rm, config.planner.criterion);
  SubtaskSearchOptions so;
  if (const char* n = std::getenv("NODES")) so.nodes = std::atoi(n);
  SubtaskSearchStats st;
  for (int k = 2; k < 3; ++k) {
    auto cls = seed_subtask(p, k, so, st);
    deform_subtask(p, k, cls, so, config.deform, st);
    std::printf("attempts %ld seeds %ld cycles %ld deformations %ld left %ld nc %ld seed s %.2f deform s %.2f\n", st.attempts, st.seeds, st.cycles, st.deformations, st.left_class, st.not_converged, st.seed_seconds, st.deform_seconds);
    for (const auto& e : rm.graph->subtasks()[k].roadmap.edges) std::printf("edge %d: %d->%d (%d,%d)  maps %d%d %d%d\n", e.number, e.from, e.to, e.crossings[0], e.crossings[1], rm.graph->subtasks()[k].start_map[0], rm.graph->subtasks()[k].start_map[1], rm.graph->subtasks()[k].end_map[0], rm.graph->subtasks()[k].end_map[1]);
    for (const auto& c : cls) {
      std::printf("k %d class %d->%d (%d,%d) edge %d seeds %zu:", k, c.key.from, c.key.to, c.key.crossings[0], c.key.crossings[1],
                  c.key.edge_number, c.seeds.size());
      for (const auto& o : c.optima) std::printf(" %.8f", o.cost);
      std::printf("\n");
    }
  }
}
}  // namespace bb::global
namespace bb::global {
TEST(BbDebug, DoubleVia) {
  const auto config = io::load_config(std::string(BBPLAN_SOURCE_DIR) + "/experiments/ch3_general.yaml");
  const roadmap::PlanarThreeRBifurcations model(*config.chain, config.task->space());
  const auto rm = roadmap::build_roadmap(*config.chain, *config.task, model);
  GlobalProblem p(*config.chain, *config.task, model, rm, config.planner.criterion);
  const int k = 2;
  std::printf("shifts %zu\n", p.period_shifts(k).size());
  for (auto& s : p.period_shifts(k)) std::printf("  shift %g %g %g\n", s[0], s[1], s[2]);
  const auto& a = rm.node_paths[k][0];
  const auto& b = rm.node_paths[k + 1][0];
  const JointVector qa = a.configuration(a.lower_bound() + 0.5 * a.length());
  const JointVector qb = b.configuration(b.lower_bound() + 0.5 * b.length());
  std::vector<JointVector> shifts{JointVector()};
  for (auto& s : p.period_shifts(k)) shifts.push_back(s), shifts.push_back(-s);
  for (const std::vector<int> plan : {std::vector<int>{}, {0}, {1}, {0, 1}, {1, 0}})
    for (size_t sh = 0; sh < shifts.size(); ++sh) {
      const auto path = connect_subtask(p, k, qa, qb, plan, shifts[sh]);
      if (!path) {
        std::printf("plan %zu shift %zu: failed\n", plan.size() ? plan[0] * 10 + (plan.size() > 1 ? plan[1] : 9) : 99, sh);
        continue;
      }
      const auto c = p.classify(k, *path);
      auto cr = roadmap::connection_crossings(model, rm.subtasks[k].sheet, *config.task, p.tracer, *path, rm.subtasks[k].t0, rm.subtasks[k].t1);
      std::printf("plan %zu shift %zu: %d->%d (%d,%d) edge %d crossings:", plan.size() ? plan[0] * 10 + (plan.size() > 1 ? plan[1] : 9) : 99, sh,
                  c.from, c.to, c.crossings[0], c.crossings[1], c.edge_number);
      for (auto& x : cr) std::printf(" [%.3f p%d %+d]", x.t, x.path, x.sign);
      std::printf("\n");
    }
}
}  // namespace bb::global
