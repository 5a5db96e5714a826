#include "rikc/problem.hpp"

#include <string>

#include "rikc/forward_map.hpp"

namespace bb::rikc {

Problem::Problem(PlanarChain chain, TaskManipulationPath task, Criterion criterion, EndConditions ends)
    : chain_(std::make_shared<const PlanarChain>(std::move(chain))),
      task_(std::make_shared<const TaskManipulationPath>(std::move(task))),
      criterion_(criterion),
      ends_(std::move(ends)) {
  check_compatible(*chain_, task_->space());
  for (const int end : {0, 1}) {
    const char* name = end == 0 ? "start" : "end";
    const auto& q = end == 0 ? ends_.start : ends_.end;
    if (!holds_end(ends_.boundary, end)) {
      if (q)
        throw InvalidInput(std::string(name) + ": a fixed " + name + " configuration with boundary " +
                           to_string(ends_.boundary) + ", which does not hold it");
      continue;
    }
    if (!q)
      throw InvalidInput(std::string(name) + ": boundary " + to_string(ends_.boundary) + " needs the fixed " + name +
                         " configuration");
    chain_->check_configuration_size(q->size());
    for (int i = 0; i < q->size(); ++i)
      if ((*q)[i] < chain_->lower_limit(i) || (*q)[i] > chain_->upper_limit(i))
        throw InvalidInput(std::string(name) + ": the fixed configuration's " + chain_->coordinate_name(i) + " = " +
                           std::to_string((*q)[i]) + " is outside its limits");
    TaskVector x, f, e;
    task_->evaluate(static_cast<double>(end), x);
    forward_map(*chain_, task_->space(), *q, f);
    task_difference(task_->space(), f, x, e);
    if (!(e.norm() <= 1e-6))
      throw InvalidInput(std::string(name) + ": the fixed configuration misses the task at t = " + std::to_string(end) +
                         " by " + std::to_string(e.norm()) + " (more than 1e-6: project it onto the task first)");
  }
}

}  // namespace bb::rikc
