#pragma once
// The whole self-motion manifolds at a fixed set of task points, traced once and shared by the
// deformations whose nodes lie on those points (our addition to Sec. 3.6). The thesis traces each
// node's self-motion path afresh, bounded at the prescribed arc length s either side, and
// re-centres and optimises again wherever the optimum touches +-s; through the atlas a node gets
// the whole component of the manifold through it instead: closed, or open between the limits and
// singularities that end it. A node on it has no +-s bound, so its deformation never re-centres,
// and the tracing of a component is done once for every deformation that meets it (ch3_general's
// Step 5: 44,600 node paths from 1,900 traces).
//
// Deterministic: at the first request at a point the components through its seeds are traced, each
// from the first seed (given in a fixed order) on it, never from a configuration that asked; a
// request gets the nearest of them, so the paths the atlas hands out depend on the seeds and the
// request alone, not on the order in which threads ask (the bb-algorithm's results are the same at
// any thread count). A request on no seed's component is traced from itself each time and kept by
// no one.
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "selfmotion/self_motion_tracer.hpp"

namespace bb::selfmotion {

class SelfMotionAtlas {
 public:
  /// options: of the whole traces (max_arc_length: how far a trace goes either way at most, where
  /// it stops as kMaxArcLength; the default 50 W-lengths is many times the Ch. 3 arm's manifolds)
  SelfMotionAtlas(const rikc::PlanarChain& chain, rikc::TaskSpace space, TraceOptions options);

  /// A task point and the configurations its components are traced from (at the first request
  /// there), in the order that picks each component's start (each first corrected onto x; one that
  /// does not converge is dropped). Not thread-safe: every point is added before the first
  /// path_through.
  void add_point(const TaskVector& x, const std::vector<JointVector>& seeds);

  /// The whole component through q (on the task at x, up to the tracer's tolerance) at the point
  /// within 1e-9 of x (max norm): of the point's seeded components the nearest to q within kOnPath,
  /// re-based at q's projection onto it (psi = 0 there) and its angles moved by whole turns onto
  /// q's; on none of them, the trace from q. nullopt where x is no point of the atlas, or q is on no
  /// seeded component and cannot be traced (outside the limits, off the task, singular).
  /// Thread-safe.
  [[nodiscard]] std::optional<SelfMotionPath> path_through(const TaskVector& x, const JointVector& q) const;

  /// (served and unseeded count requests: where threads ask ahead of need, as Step 5's look-ahead
  /// does, they depend on the threads' timing; traced depends on the points asked about)
  struct Counts {
    long served = 0;    ///< paths handed out from a seeded component
    long traced = 0;    ///< components traced from a seed (kept)
    long unseeded = 0;  ///< paths traced from the asking configuration (on no seed's component)
  };
  [[nodiscard]] Counts counts() const { return {served_.load(), traced_.load(), unseeded_.load()}; }
  [[nodiscard]] size_t points() const { return points_.size(); }

  /// A configuration lies on a path when its projection onto it is nearer than this (joint space,
  /// angles modulo 2 pi): the Hermite interpolation between a trace's samples (up to 0.05 apart) is
  /// off the manifold by up to ~1e-6, while two components of one task point lie apart by far more
  /// but next to a bifurcation point, where both end (located to 1e-10); there the nearer wins.
  static constexpr double kOnPath = 1e-4;

 private:
  struct Point {
    TaskVector x;
    std::vector<JointVector> seeds;
    std::mutex mutex;  // guards traced and components until traced (then both stay as they are)
    bool traced = false;
    std::vector<std::shared_ptr<const SelfMotionPath>> components;
  };
  [[nodiscard]] Point* point_at(const TaskVector& x) const;
  void trace_components(Point& p) const;
  [[nodiscard]] std::optional<SelfMotionPath> through(const SelfMotionPath& component, const JointVector& q, double psi) const;

  const rikc::PlanarChain& chain_;
  rikc::TaskSpace space_;
  TraceOptions options_;
  std::vector<std::unique_ptr<Point>> points_;
  mutable std::atomic<long> served_{0}, traced_{0}, unseeded_{0};
};

}  // namespace bb::selfmotion
