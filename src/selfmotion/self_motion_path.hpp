#pragma once
// A self-motion path q(psi): joint configurations realising one task point x, parametrised by arc
// length psi in the W-metric (3.5)-(3.6), with the reason each end stops (Sec. 3.4.4). Stored as
// samples with their exact tangents dq/dpsi and evaluated by cubic Hermite interpolation (a C^1
// cubic spline in psi). A closed path is periodic: q(psi + length) = q(psi) + period_shift, where
// the shift holds the multiples of 2 pi its joint angles gain over one cycle. The samples are shared
// by the paths re-based from one another and by the pieces cut from it (rebased() and around() copy
// no sample).
#include <memory>
#include <string>
#include <vector>

#include "rikc/types.hpp"

namespace bb::selfmotion {

enum class StopReason {
  kLimit,         ///< a joint or compliance limit (`coordinate`, `upper`)
  kSingularity,   ///< the smallest singular value of J reaches zero (a bifurcation point)
  kClosed,        ///< the path returned to its start: a closed manifold
  kMaxArcLength,  ///< the prescribed arc length was reached
  kFailed,        ///< the tracer could not continue (no step above the minimum converged)
  kTerminated,    ///< the termination condition stopped the trace here (a partial path)
};
[[nodiscard]] const char* to_string(StopReason reason);

struct SelfMotionStop {
  StopReason reason = StopReason::kMaxArcLength;
  double psi = 0.0;              ///< arc length at the stop
  int coordinate = -1;           ///< the limited coordinate (kLimit)
  bool upper = false;            ///< at its upper limit (kLimit)
  double smallest_singular = 0;  ///< sigma_min(J) / sigma_max(J) at the stop
};

class SelfMotionPath {
 public:
  /// psi strictly increasing; q and dq (unit W-speed tangents) one per psi. angle_coordinates: how
  /// many leading coordinates are revolute angles (compared modulo 2 pi by project()).
  SelfMotionPath(std::vector<double> psi, std::vector<JointVector> q, std::vector<JointVector> dq,
                 SelfMotionStop lower, SelfMotionStop upper, int angle_coordinates,
                 bool closed = false, JointVector period_shift = {});

  [[nodiscard]] double lower_bound() const { return lo_ - origin_; }
  [[nodiscard]] double upper_bound() const { return hi_ - origin_; }
  [[nodiscard]] double length() const { return hi_ - lo_; }
  [[nodiscard]] bool closed() const { return closed_; }
  [[nodiscard]] const JointVector& period_shift() const { return shift_; }
  [[nodiscard]] const SelfMotionStop& lower_stop() const { return lower_; }
  [[nodiscard]] const SelfMotionStop& upper_stop() const { return upper_; }
  [[nodiscard]] int angle_coordinates() const { return angle_coordinates_; }

  /// q(psi); outside the bounds a closed path continues periodically, an open one is clamped.
  [[nodiscard]] JointVector configuration(double psi) const;
  /// dq/dpsi at psi.
  [[nodiscard]] JointVector derivative(double psi) const;
  /// d^2q/dpsi^2 of the Hermite cubic at psi (piecewise linear in psi: the path is C^1).
  [[nodiscard]] JointVector second_derivative(double psi) const;

  struct Projection {
    double psi = 0.0;
    double distance = 0.0;  ///< |q - q(psi)| with angles compared modulo 2 pi
  };
  /// The point of the path nearest to q (Euclidean in joint space, angles modulo 2 pi).
  [[nodiscard]] Projection project(const JointVector& q) const;
  /// The same path with psi = 0 at `centre` (its samples and stops moved along psi) and every
  /// configuration moved by `turns` (whole turns of the angles: the same manifold, another copy of
  /// its angles; empty: none). Shares the samples: no copy of them.
  [[nodiscard]] SelfMotionPath rebased(double centre, const JointVector& turns = {}) const;
  /// The piece [centre - s, centre + s] of the path this one was cut from (the whole traced path,
  /// whatever piece of it this one is), re-based to psi = 0 at `centre`: what a trace of +-s from
  /// q(centre) gives (SelfMotionTracer::try_trace with max_arc_length s), up to the interpolation,
  /// without tracing. Its ends are kMaxArcLength stops, or the traced path's own stops where the
  /// piece reaches them; a closed path no longer than s is kept whole, as a trace closes on it.
  /// Shares the samples. s > 0, and the centre on the path (an open one's bounds); else
  /// bb::InvalidInput.
  [[nodiscard]] SelfMotionPath around(double centre, double s) const;

  /// The samples' arc lengths, configurations and tangents (copies, re-based and turned; a cut
  /// piece has the samples inside it and two at its ends).
  [[nodiscard]] size_t sample_count() const { return cut_ ? arc_lengths().size() : s_->psi.size(); }
  [[nodiscard]] std::vector<double> arc_lengths() const;
  [[nodiscard]] std::vector<JointVector> configurations() const;
  [[nodiscard]] std::vector<JointVector> tangents() const;
  /// The sample i whose segment [psi_i, psi_i+1] holds psi (the first or last beyond the ends; psi
  /// not wrapped).
  [[nodiscard]] size_t segment(double psi) const;

 private:
  // the stored arc length p of a path's psi (p = psi + origin_), wrapped into the stored bounds of a
  // closed path (the whole cycles in `cycles`), clamped into those of an open one
  [[nodiscard]] double wrap_psi(double psi, int& cycles) const;
  [[nodiscard]] size_t stored_segment(double p) const;
  // The Hermite cubic's order-th derivative (0, 1, 2) at psi, whole-period shift and turns included.
  [[nodiscard]] JointVector hermite(double psi, int order) const;
  [[nodiscard]] double distance(const JointVector& a, const JointVector& b) const;

  // a cut piece's samples as a path of its own (project() and segment() on a piece)
  [[nodiscard]] SelfMotionPath uncut() const;

  struct Samples {
    std::vector<double> psi;
    std::vector<JointVector> q, dq;
    SelfMotionStop lower, upper;  // the traced path's own stops (stored arc lengths)
    bool periodic = false;        // closed: evaluated periodically beyond its samples
  };
  std::shared_ptr<const Samples> s_;
  double origin_ = 0.0;  // the stored arc length at psi = 0
  double lo_ = 0.0, hi_ = 0.0;  // the stored arc lengths of the bounds (the samples' ends unless cut)
  bool cut_ = false;     // a piece of the samples (around())
  JointVector turns_;    // added to every stored configuration (empty: none)
  SelfMotionStop lower_, upper_;
  int angle_coordinates_ = 0;
  bool closed_ = false;
  JointVector shift_;
};

/// a - b with the first `angle_coordinates` entries wrapped into (-pi, pi].
[[nodiscard]] JointVector wrapped_difference(const JointVector& a, const JointVector& b, int angle_coordinates);

}  // namespace bb::selfmotion
