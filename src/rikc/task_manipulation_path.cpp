#include "rikc/task_manipulation_path.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdio>

namespace bb::rikc {
namespace {

// The time map of a window, t0 + tau dt, or of a shifted cycle, tau + t0 modulo 1.
struct TimeMap {
  double t0 = 0.0, dt = 1.0;
  bool cyclic = false;
  [[nodiscard]] double operator()(double tau) const {
    const double t = t0 + tau * dt;
    return cyclic && t > 1.0 ? t - 1.0 : t;
  }
};

// x(map(tau)) and its tau-derivative.
class WindowMotion final : public MotionPath {
 public:
  WindowMotion(std::shared_ptr<const MotionPath> base, TimeMap map) : base_(std::move(base)), map_(map) {}
  [[nodiscard]] int dim() const override { return base_->dim(); }
  void evaluate(double t, TwistVector* x, TwistVector* xdot) const override {
    base_->evaluate(map_(t), x, xdot);
    if (xdot) *xdot *= map_.dt;
  }

 private:
  std::shared_ptr<const MotionPath> base_;
  TimeMap map_;
};

class WindowCompliance final : public CompliancePath {
 public:
  WindowCompliance(std::shared_ptr<const CompliancePath> base, TimeMap map) : base_(std::move(base)), map_(map) {}
  [[nodiscard]] int dim() const override { return base_->dim(); }
  void evaluate(double t, ComplianceMatrix* c, ComplianceMatrix* cdot) const override {
    base_->evaluate(map_(t), c, cdot);
    if (cdot) *cdot *= map_.dt;
  }

 private:
  std::shared_ptr<const CompliancePath> base_;
  TimeMap map_;
};

}  // namespace

TaskManipulationPath TaskManipulationPath::window(double t0, double t1) const {
  if (!(t0 >= 0.0 && t0 < t1 && t1 <= 1.0))
    throw InvalidInput("task window [" + std::to_string(t0) + ", " + std::to_string(t1) + "] is not inside [0, 1]");
  const TimeMap map{t0, t1 - t0, false};
  auto compliance = compliance_ ? std::make_shared<WindowCompliance>(compliance_, map) : nullptr;
  TaskSpace space = space_;
  return TaskManipulationPath(space, std::make_shared<WindowMotion>(motion_, map), std::move(compliance));
}

TaskManipulationPath TaskManipulationPath::shifted(double t0) const {
  if (!(t0 >= 0.0 && t0 < 1.0)) throw InvalidInput("task shift " + std::to_string(t0) + " is not in [0, 1)");
  const TimeMap map{t0, 1.0, true};
  auto compliance = compliance_ ? std::make_shared<WindowCompliance>(compliance_, map) : nullptr;
  TaskSpace space = space_;
  return TaskManipulationPath(space, std::make_shared<WindowMotion>(motion_, map), std::move(compliance));
}

double TaskManipulationPath::cycle_gap() const {
  TaskVector x0, x1, v0, v1;
  evaluate(0.0, x0, &v0);
  evaluate(1.0, x1, &v1);
  return std::max((x1 - x0).cwiseAbs().maxCoeff(), (v1 - v0).cwiseAbs().maxCoeff());
}

TaskManipulationPath::TaskManipulationPath(TaskSpace space, std::shared_ptr<const MotionPath> motion,
                                           std::shared_ptr<const CompliancePath> compliance)
    : space_(space), motion_(std::move(motion)), compliance_(std::move(compliance)) {
  if (!motion_) throw InvalidInput("task.motion: missing");
  if (motion_->dim() != space_.kinematic_dim())
    throw InvalidInput("task.motion: a " + space_.name() + " task needs " + std::to_string(space_.kinematic_dim()) +
                       " kinematic coordinates per point, got " + std::to_string(motion_->dim()));
  space_.compliance = compliance_ != nullptr;
  if (compliance_ && compliance_->dim() != space_.kinematic_dim())
    throw InvalidInput("task.compliance: a " + space_.name() + " task needs a " +
                       std::to_string(space_.kinematic_dim()) + "x" + std::to_string(space_.kinematic_dim()) +
                       " compliance, got " + std::to_string(compliance_->dim()) + "x" +
                       std::to_string(compliance_->dim()));
}

void TaskManipulationPath::evaluate(double t, TaskVector& x, TaskVector* xdot) const {
  const int mp = space_.kinematic_dim();
  TwistVector xp, xpdot;
  motion_->evaluate(t, &xp, xdot ? &xpdot : nullptr);
  x.resize(space_.dim());
  x.head(mp) = xp;
  if (xdot) {
    xdot->resize(space_.dim());
    xdot->head(mp) = xpdot;
  }
  if (!compliance_) return;
  const int mc = space_.compliance_dim();
  ComplianceMatrix c, cdot;
  compliance_->evaluate(t, &c, xdot ? &cdot : nullptr);
  sort_upper(c, x.segment(mp, mc));
  if (xdot) sort_upper(cdot, xdot->segment(mp, mc));
}

ComplianceMatrix TaskManipulationPath::compliance(double t) const {
  if (!compliance_) throw InvalidInput("task.compliance: the task has no compliance path");
  ComplianceMatrix c;
  compliance_->evaluate(t, &c, nullptr);
  return c;
}

void TaskManipulationPath::validate(int samples) const {
  TaskVector x;
  for (int k = 0; k < samples; ++k) {
    const double t = samples == 1 ? 0.0 : static_cast<double>(k) / (samples - 1);
    evaluate(t, x, nullptr);
    if (!x.allFinite()) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "task: the path is not finite at t = %.6g", t);
      throw InvalidInput(buf);
    }
    if (!compliance_) continue;
    const ComplianceMatrix c = compliance(t);
    const Eigen::SelfAdjointEigenSolver<ComplianceMatrix> eig(c, Eigen::EigenvaluesOnly);
    if (!(eig.eigenvalues().minCoeff() > 0.0)) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "task.compliance: not positive definite at t = %.6g (smallest eigenvalue %.6g)", t,
                    eig.eigenvalues().minCoeff());
      throw InvalidInput(buf);
    }
  }
}

}  // namespace bb::rikc
