#include "selfmotion/self_motion_path.hpp"

#include <algorithm>
#include <cmath>

#include "rikc/task_space.hpp"

namespace bb::selfmotion {

const char* to_string(StopReason reason) {
  switch (reason) {
    case StopReason::kLimit: return "limit";
    case StopReason::kSingularity: return "singularity";
    case StopReason::kClosed: return "closed";
    case StopReason::kMaxArcLength: return "max_arc_length";
    case StopReason::kFailed: return "failed";
    case StopReason::kTerminated: return "terminated";
  }
  return "?";
}

JointVector wrapped_difference(const JointVector& a, const JointVector& b, int angle_coordinates) {
  JointVector d = a - b;
  for (int i = 0; i < angle_coordinates; ++i) d[i] = wrap_angle(d[i]);
  return d;
}

SelfMotionPath::SelfMotionPath(std::vector<double> psi, std::vector<JointVector> q, std::vector<JointVector> dq,
                               SelfMotionStop lower, SelfMotionStop upper, int angle_coordinates, bool closed,
                               JointVector period_shift)
    : psi_(std::move(psi)),
      q_(std::move(q)),
      dq_(std::move(dq)),
      lower_(lower),
      upper_(upper),
      angle_coordinates_(angle_coordinates),
      closed_(closed),
      shift_(std::move(period_shift)) {
  if (psi_.size() < 2 || q_.size() != psi_.size() || dq_.size() != psi_.size())
    throw InvalidInput("self-motion path: expected at least 2 samples with one configuration and tangent each");
  for (size_t i = 1; i < psi_.size(); ++i)
    if (!(psi_[i] > psi_[i - 1])) throw InvalidInput("self-motion path: arc lengths must increase");
  if (shift_.size() == 0) shift_.setZero(q_.front().size());
}

size_t SelfMotionPath::segment(double psi) const {
  const auto it = std::upper_bound(psi_.begin(), psi_.end(), psi);
  const auto i = static_cast<size_t>(std::max<std::ptrdiff_t>(1, it - psi_.begin()));
  return std::min(i, psi_.size() - 1) - 1;
}

double SelfMotionPath::wrap_psi(double psi, int& cycles) const {
  cycles = 0;
  if (!closed_) return std::clamp(psi, psi_.front(), psi_.back());
  const double L = length();
  const double k = std::floor((psi - psi_.front()) / L);
  cycles = static_cast<int>(k);
  return psi - k * L;
}

JointVector SelfMotionPath::hermite(double psi, int order) const {
  int cycles;
  const double p = wrap_psi(psi, cycles);
  const size_t i = segment(p);
  const double h = psi_[i + 1] - psi_[i];
  const double s = (p - psi_[i]) / h;
  // weights of q_i, dq_i, q_i+1, dq_i+1 in the cubic Hermite basis and its derivatives in psi
  double a0, b0, a1, b1;
  if (order == 0) {
    a0 = (1 + 2 * s) * (1 - s) * (1 - s), b0 = h * s * (1 - s) * (1 - s);
    a1 = s * s * (3 - 2 * s), b1 = h * s * s * (s - 1);
  } else if (order == 1) {
    a0 = 6 * s * (s - 1) / h, b0 = (1 - s) * (1 - 3 * s);
    a1 = -a0, b1 = s * (3 * s - 2);
  } else {
    a0 = (12 * s - 6) / (h * h), b0 = (6 * s - 4) / h;
    a1 = -a0, b1 = (6 * s - 2) / h;
  }
  JointVector q = a0 * q_[i] + b0 * dq_[i] + a1 * q_[i + 1] + b1 * dq_[i + 1];
  if (order == 0 && cycles != 0) q += static_cast<double>(cycles) * shift_;
  return q;
}

JointVector SelfMotionPath::configuration(double psi) const { return hermite(psi, 0); }
JointVector SelfMotionPath::derivative(double psi) const { return hermite(psi, 1); }
JointVector SelfMotionPath::second_derivative(double psi) const { return hermite(psi, 2); }

double SelfMotionPath::distance(const JointVector& a, const JointVector& b) const {
  return wrapped_difference(a, b, angle_coordinates_).norm();
}

SelfMotionPath SelfMotionPath::rebased(double centre, const JointVector& turns) const {
  std::vector<double> psi = psi_;
  for (double& v : psi) v -= centre;
  std::vector<JointVector> q = q_;
  if (turns.size() != 0)
    for (JointVector& v : q) v += turns;
  SelfMotionStop lower = lower_, upper = upper_;
  lower.psi -= centre;
  upper.psi -= centre;
  return {std::move(psi), std::move(q), dq_, lower, upper, angle_coordinates_, closed_, shift_};
}

SelfMotionPath::Projection SelfMotionPath::project(const JointVector& q) const {
  size_t best = 0;
  double best_d = distance(q, q_[0]);
  for (size_t i = 1; i < q_.size(); ++i) {
    const double d = distance(q, q_[i]);
    if (d < best_d) best_d = d, best = i;
  }
  // refine on the neighbouring segments by golden-section search of the distance
  // a closed path continues across its seam: there the neighbouring segment is at the other end
  const size_t last = psi_.size() - 1;
  const double a0 = best > 0 ? psi_[best - 1] : (closed_ ? psi_[0] - (psi_[last] - psi_[last - 1]) : psi_[0]);
  const double b0 = best < last ? psi_[best + 1] : (closed_ ? psi_[last] + (psi_[1] - psi_[0]) : psi_[last]);
  double a = a0, b = b0;
  constexpr double kGolden = 0.6180339887498949;
  double c = b - kGolden * (b - a), d = a + kGolden * (b - a);
  double fc = distance(q, configuration(c)), fd = distance(q, configuration(d));
  for (int it = 0; it < 80 && b - a > 1e-14 * std::max(1.0, std::abs(a)); ++it) {
    if (fc < fd) {
      b = d, d = c, fd = fc;
      c = b - kGolden * (b - a);
      fc = distance(q, configuration(c));
    } else {
      a = c, c = d, fc = fd;
      d = a + kGolden * (b - a);
      fd = distance(q, configuration(d));
    }
  }
  Projection p;
  p.psi = 0.5 * (a + b);
  p.distance = distance(q, configuration(p.psi));
  if (best_d < p.distance) p.psi = psi_[best], p.distance = best_d;
  return p;
}

}  // namespace bb::selfmotion
