#pragma once
// Small operations on sampled joint paths shared by the bb-algorithm and its baselines: lifts by
// whole turns of the revolute angles, concatenation, the time map of a sub-task window, and the
// comparison of two locally optimal paths.
#include <vector>

#include "instant/instantaneous_planner.hpp"
#include "instant/sample_interpolation.hpp"
#include "rikc/planar_chain.hpp"

namespace bb::global {

using Samples = std::vector<instant::PathSample>;

/// q moved by whole turns of its first `angles` coordinates to lie nearest to ref.
[[nodiscard]] JointVector lift_near(const JointVector& q, const JointVector& ref, int angles);
/// Every sample moved by the same whole turns, so that the first sample lies nearest to ref.
void lift_path_near(Samples& path, const JointVector& ref, int angles);
/// dst followed by src (its first sample dropped when it repeats dst's last time).
void append(Samples& dst, const Samples& src);
/// The samples mapped from t in [t0, t1] to tau = (t - t0) / (t1 - t0), and back.
[[nodiscard]] Samples to_window(const Samples& path, double t0, double t1);
[[nodiscard]] Samples from_window(const Samples& path, double t0, double t1);
/// The path's piece over [t0, t1]: its samples inside, and its interpolated configurations at t0
/// and t1 where it has no sample there (t and q; a piece of a deformed path, as a seed: Step 5's
/// bound repair).
[[nodiscard]] Samples piece_of(const Samples& path, double t0, double t1);
/// q(t) by linear interpolation of the samples (clamped to their time span).
using instant::interpolate;
/// The largest joint-space distance between two paths at `checks` uniform times of [t0, t1], angles
/// compared modulo 2 pi.
[[nodiscard]] double path_distance(const Samples& a, const Samples& b, double t0, double t1, int angles, int checks = 21);

}  // namespace bb::global
