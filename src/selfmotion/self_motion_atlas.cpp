#include "selfmotion/self_motion_atlas.hpp"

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

std::optional<SelfMotionPath> SelfMotionAtlas::through(const SelfMotionPath& component, const JointVector& q) const {
  const auto projection = component.project(q);
  if (!(projection.distance < kOnPath)) return std::nullopt;
  JointVector turns = q - component.configuration(projection.psi);
  for (int i = 0; i < turns.size(); ++i)
    turns[i] = i < chain_.kinematic_joints() ? 2.0 * std::numbers::pi * std::round(turns[i] / (2.0 * std::numbers::pi)) : 0.0;
  return component.rebased(projection.psi, turns);
}

std::optional<SelfMotionPath> SelfMotionAtlas::path_through(const TaskVector& x, const JointVector& q) const {
  Point* p = point_at(x);
  if (!p) return std::nullopt;
  std::vector<std::shared_ptr<const SelfMotionPath>> known;
  {
    const std::lock_guard lock(p->mutex);
    known = p->components;
  }
  for (const auto& c : known)
    if (auto path = through(*c, q)) {
      ++served_;
      return path;
    }
  // on no component traced so far: its component traced from q, then from the first seed on it
  SelfMotionTracer tracer(chain_, space_, options_);
  auto local = tracer.try_trace(p->x, q);
  if (!local.path) return std::nullopt;
  for (const JointVector& seed : p->seeds) {
    if (!(local.path->project(seed).distance < kOnPath)) continue;
    const std::lock_guard lock(p->mutex);  // (traced under the lock: another thread asking about this point waits for it)
    for (const auto& c : p->components)  // another thread may have traced it meanwhile, from the same seed
      if (auto path = through(*c, q)) {
        ++served_;
        return path;
      }
    auto canonical = tracer.try_trace(p->x, seed);
    if (!canonical.path) break;
    auto component = std::make_shared<const SelfMotionPath>(std::move(*canonical.path));
    auto path = through(*component, q);
    if (!path) break;  // (q within kOnPath of the trace from q, not of the seed's: taken from q)
    p->components.push_back(std::move(component));
    ++traced_;
    return path;
  }
  ++unseeded_;
  return std::move(local.path);
}

}  // namespace bb::selfmotion
