#include "global/joint_path.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "rikc/task_space.hpp"

namespace bb::global {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}

JointVector lift_near(const JointVector& q, const JointVector& ref, int angles) {
  JointVector out = q;
  for (int i = 0; i < angles; ++i) out[i] += kTwoPi * std::round((ref[i] - q[i]) / kTwoPi);
  return out;
}

void lift_path_near(Samples& path, const JointVector& ref, int angles) {
  if (path.empty()) return;
  const JointVector shift = lift_near(path.front().q, ref, angles) - path.front().q;
  for (auto& s : path) s.q += shift;
}

void append(Samples& dst, const Samples& src) {
  size_t first = 0;
  if (!dst.empty() && !src.empty() && std::abs(src.front().t - dst.back().t) < 1e-12) first = 1;
  dst.insert(dst.end(), src.begin() + static_cast<std::ptrdiff_t>(first), src.end());
}

Samples to_window(const Samples& path, double t0, double t1) {
  Samples out;
  out.reserve(path.size());
  for (const auto& s : path)
    if (s.t >= t0 - 1e-12 && s.t <= t1 + 1e-12) {
      out.push_back(s);
      out.back().t = std::clamp((s.t - t0) / (t1 - t0), 0.0, 1.0);
    }
  return out;
}

Samples from_window(const Samples& path, double t0, double t1) {
  Samples out = path;
  for (auto& s : out) s.t = t0 + s.t * (t1 - t0);
  return out;
}

Samples piece_of(const Samples& path, double t0, double t1) {
  Samples out;
  const auto at = [&](double t) {
    instant::PathSample s = path.front();
    s.t = t;
    s.q = interpolate(path, t);
    return s;
  };
  if (path.empty()) return out;
  constexpr double kSame = 1e-12;
  if (!std::any_of(path.begin(), path.end(), [&](const auto& s) { return std::abs(s.t - t0) <= kSame; })) out.push_back(at(t0));
  for (const auto& s : path)
    if (s.t >= t0 - kSame && s.t <= t1 + kSame) out.push_back(s);
  if (!std::any_of(path.begin(), path.end(), [&](const auto& s) { return std::abs(s.t - t1) <= kSame; })) out.push_back(at(t1));
  return out;
}

double path_distance(const Samples& a, const Samples& b, double t0, double t1, int angles, int checks) {
  double d = 0.0;
  for (int i = 0; i < checks; ++i) {
    const double t = t0 + (t1 - t0) * i / (checks - 1);
    JointVector e = interpolate(a, t) - interpolate(b, t);
    for (int j = 0; j < angles; ++j) e[j] = wrap_angle(e[j]);
    d = std::max(d, e.norm());
  }
  return d;
}

}  // namespace bb::global
