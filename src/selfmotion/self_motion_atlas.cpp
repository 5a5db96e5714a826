#include "selfmotion/self_motion_atlas.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bb::selfmotion {

SelfMotionAtlas::SelfMotionAtlas(const rikc::PlanarChain& chain, rikc::TaskSpace space, TraceOptions options)
    : chain_(chain), space_(space), options_(options) {
  options_.validate();
}

void SelfMotionAtlas::add_point(const TaskVector& x, const std::vector<JointVector>& seeds) {
  if (x.size() != space_.dim())
    throw InvalidInput("self-motion atlas: expected a task point of " + std::to_string(space_.dim()) + " coordinates");
  SelfMotionTracer tracer(chain_, space_, options_);
  auto point = std::make_unique<Point>();
  point->x = x;
  for (JointVector q : seeds) {
    if (q.size() != chain_.joint_coordinates())
      throw InvalidInput("self-motion atlas: expected seeds of " + std::to_string(chain_.joint_coordinates()) + " joint coordinates");
    if (tracer.correct(x, q)) point->seeds.push_back(q);
  }
  points_.push_back(std::move(point));
}

SelfMotionAtlas::Point* SelfMotionAtlas::point_at(const TaskVector& x) const {
  for (const auto& p : points_)
    if (p->x.size() == x.size() && (p->x - x).lpNorm<Eigen::Infinity>() <= 1e-9) return p.get();
  return nullptr;
}

std::optional<SelfMotionPath> SelfMotionAtlas::through(const SelfMotionPath& component, const JointVector& q,
                                                      double psi) const {
  JointVector turns = q - component.configuration(psi);
  for (int i = 0; i < turns.size(); ++i)
    turns[i] = i < chain_.kinematic_joints() ? 2.0 * std::numbers::pi * std::round(turns[i] / (2.0 * std::numbers::pi)) : 0.0;
  return component.rebased(psi, turns);
}

void SelfMotionAtlas::trace_components(Point& p) const {
  // every seed's component, in the order of the seeds, skipping the seeds on one traced before (a
  // seed the tracer cannot start from, a singular one at a pinch, is skipped too)
  SelfMotionTracer tracer(chain_, space_, options_);
  for (const JointVector& seed : p.seeds) {
    if (std::any_of(p.components.begin(), p.components.end(),
                    [&](const auto& c) { return c->project(seed).distance < kOnPath; }))
      continue;
    auto traced = tracer.try_trace(p.x, seed);
    if (!traced.path) continue;
    p.components.push_back(std::make_shared<const SelfMotionPath>(std::move(*traced.path)));
    ++traced_;
  }
  p.traced = true;
}

std::optional<SelfMotionPath> SelfMotionAtlas::path_through(const TaskVector& x, const JointVector& q) const {
  Point* p = point_at(x);
  if (!p) return std::nullopt;
  {
    const std::lock_guard lock(p->mutex);  // (another thread asking about this point waits for its traces)
    if (!p->traced) trace_components(*p);
  }
  // the nearest component within kOnPath (the earliest seed's on a tie: at a pinch q may lie next
  // to two); the components are fixed once traced, so the answer depends on q alone
  const SelfMotionPath* best = nullptr;
  SelfMotionPath::Projection nearest{0.0, kOnPath};
  for (const auto& c : p->components) {
    const auto projection = c->project(q);
    if (projection.distance < nearest.distance) nearest = projection, best = c.get();
  }
  if (best) {
    ++served_;
    return through(*best, q, nearest.psi);
  }
  SelfMotionTracer tracer(chain_, space_, options_);
  auto local = tracer.try_trace(p->x, q);
  if (!local.path) return std::nullopt;
  ++unseeded_;
  return std::move(local.path);
}

}  // namespace bb::selfmotion
