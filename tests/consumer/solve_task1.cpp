// A program outside bbplan's tree: Task 1 of Sec. 3.7.2 (experiments/ch3_task1.yaml) built in
// code and solved to a certified global optimum through the installed package. Exit 0 when the
// solve certifies the optimum docs/reproduction.md gives (0.034014, its 6 printed digits: 2e-5
// relative), 1 otherwise.
#include <cmath>
#include <cstdio>
#include <memory>

#include "global/solver.hpp"
#include "rikc/thesis_models.hpp"

int main() {
  using namespace bb;
  const rikc::PlanarChain arm = rikc::chapter3_arm();
  TwistVector start(2), end(2);
  start << 0.6, 0.2;
  end << 0.3, 0.25;
  const rikc::TaskManipulationPath task(rikc::TaskSpace{rikc::TaskKind::kParticlePlanar, false},
                                        std::make_shared<rikc::LinearMotion>(start, end), nullptr);
  const rikc::Problem problem(arm, task, rikc::Criterion::kActuatorVelocity);
  // as in the README: default options, a budget (far above the second it takes) and no progress
  const global::SolveResult r = global::solve(problem, {}, {TerminationCondition::after_seconds(600), {}});
  std::printf("classes %llu, best cost %.6f, certified %s\n", static_cast<unsigned long long>(r.homotopy_classes),
              r.best_cost, r.certified ? "yes" : "no");
  const bool ok = r.certified && r.homotopy_classes == 2 && std::abs(r.best_cost - 0.034014) <= 2e-5 * 0.034014 + 5e-7;
  return ok ? 0 : 1;
}
