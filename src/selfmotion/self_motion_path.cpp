#include "selfmotion/self_motion_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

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
    : lower_(lower), upper_(upper), angle_coordinates_(angle_coordinates), closed_(closed), shift_(std::move(period_shift)) {
  if (psi.size() < 2 || q.size() != psi.size() || dq.size() != psi.size())
    throw InvalidInput("self-motion path: expected at least 2 samples with one configuration and tangent each");
  for (size_t i = 1; i < psi.size(); ++i)
    if (!(psi[i] > psi[i - 1])) throw InvalidInput("self-motion path: arc lengths must increase");
  if (shift_.size() == 0) shift_.setZero(q.front().size());
  lo_ = psi.front();
  hi_ = psi.back();
  s_ = std::make_shared<const Samples>(Samples{std::move(psi), std::move(q), std::move(dq), lower, upper, closed});
}

std::vector<double> SelfMotionPath::arc_lengths() const {
  if (!cut_) {
    std::vector<double> psi = s_->psi;
    if (origin_ != 0.0)
      for (double& v : psi) v -= origin_;
    return psi;
  }
  // the piece's ends and the samples between them (a periodic path's samples repeated by cycles),
  // none within 1e-9 of an end
  const auto& P = s_->psi;
  std::vector<double> psi{lo_ - origin_};
  const double L = P.back() - P.front();
  const double first_cycle = s_->periodic ? std::floor((lo_ - P.front()) / L) : 0.0;
  const double last_cycle = s_->periodic ? std::floor((hi_ - P.front()) / L) : 0.0;
  for (double c = first_cycle; c <= last_cycle; c += 1.0)
    for (size_t i = 0; i + (s_->periodic ? 1 : 0) < P.size(); ++i) {
      const double p = P[i] + c * L;
      if (p > lo_ + 1e-9 && p < hi_ - 1e-9) psi.push_back(p - origin_);
    }
  psi.push_back(hi_ - origin_);
  return psi;
}

std::vector<JointVector> SelfMotionPath::configurations() const {
  if (!cut_) {
    std::vector<JointVector> q = s_->q;
    if (turns_.size() != 0)
      for (JointVector& v : q) v += turns_;
    return q;
  }
  std::vector<JointVector> q;
  for (const double psi : arc_lengths()) q.push_back(configuration(psi));
  return q;
}

std::vector<JointVector> SelfMotionPath::tangents() const {
  if (!cut_) return s_->dq;
  std::vector<JointVector> dq;
  for (const double psi : arc_lengths()) dq.push_back(derivative(psi));
  return dq;
}

SelfMotionPath SelfMotionPath::uncut() const {
  return {arc_lengths(), configurations(), tangents(), lower_, upper_, angle_coordinates_, closed_, shift_};
}

SelfMotionPath SelfMotionPath::around(double centre, double s) const {
  if (!(s > 0.0)) throw InvalidInput("self-motion path: a piece needs a positive half width, got " + std::to_string(s));
  if (!std::isfinite(centre) || (!closed_ && (centre < lower_bound() || centre > upper_bound())))
    throw InvalidInput("self-motion path: the piece's centre psi = " + std::to_string(centre) + " lies outside the path's [" +
                       std::to_string(lower_bound()) + ", " + std::to_string(upper_bound()) + "]");
  const auto& S = *s_;
  SelfMotionPath out = *this;
  const double c = centre + origin_;  // stored
  out.origin_ = c;
  out.cut_ = true;
  out.closed_ = false;
  double lo = c - s, hi = c + s;
  SelfMotionStop lower{StopReason::kMaxArcLength, 0.0, -1, false, 0.0}, upper = lower;
  if (S.periodic) {
    if (S.psi.back() - S.psi.front() <= s) {  // whole: the trace would close on it
      out.closed_ = true;
      out.cut_ = false;
      lo = S.psi.front(), hi = S.psi.back();
      lower = S.lower, upper = S.upper;
    }
  } else {
    if (lo <= S.psi.front()) lo = S.psi.front(), lower = S.lower;
    if (hi >= S.psi.back()) hi = S.psi.back(), upper = S.upper;
    out.cut_ = lo != S.psi.front() || hi != S.psi.back();
  }
  out.lo_ = lo, out.hi_ = hi;
  lower.psi = lo - c, upper.psi = hi - c;
  out.lower_ = lower, out.upper_ = upper;
  return out;
}

size_t SelfMotionPath::stored_segment(double p) const {
  const auto& psi = s_->psi;
  const auto it = std::upper_bound(psi.begin(), psi.end(), p);
  const auto i = static_cast<size_t>(std::max<std::ptrdiff_t>(1, it - psi.begin()));
  return std::min(i, psi.size() - 1) - 1;
}

size_t SelfMotionPath::segment(double psi) const {
  if (cut_) return uncut().segment(psi);
  return stored_segment(psi + origin_);
}

double SelfMotionPath::wrap_psi(double psi, int& cycles) const {
  cycles = 0;
  double p = psi + origin_;
  if (!closed_) p = std::clamp(p, lo_, hi_);
  if (!s_->periodic) return p;
  const double L = s_->psi.back() - s_->psi.front();
  const double k = std::floor((p - s_->psi.front()) / L);
  cycles = static_cast<int>(k);
  return p - k * L;
}

JointVector SelfMotionPath::hermite(double psi, int order) const {
  int cycles;
  const double p = wrap_psi(psi, cycles);
  const size_t i = stored_segment(p);
  const auto& P = s_->psi;
  const auto& Q = s_->q;
  const auto& D = s_->dq;
  const double h = P[i + 1] - P[i];
  const double s = (p - P[i]) / h;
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
  JointVector q = a0 * Q[i] + b0 * D[i] + a1 * Q[i + 1] + b1 * D[i + 1];
  if (order == 0) {
    if (cycles != 0) q += static_cast<double>(cycles) * shift_;
    if (turns_.size() != 0) q += turns_;
  }
  return q;
}

JointVector SelfMotionPath::configuration(double psi) const { return hermite(psi, 0); }
JointVector SelfMotionPath::derivative(double psi) const { return hermite(psi, 1); }
JointVector SelfMotionPath::second_derivative(double psi) const { return hermite(psi, 2); }

double SelfMotionPath::distance(const JointVector& a, const JointVector& b) const {
  return wrapped_difference(a, b, angle_coordinates_).norm();
}

SelfMotionPath SelfMotionPath::rebased(double centre, const JointVector& turns) const {
  SelfMotionPath out = *this;
  out.origin_ += centre;
  out.lower_.psi -= centre;
  out.upper_.psi -= centre;
  if (turns.size() != 0) out.turns_ = turns_.size() != 0 ? JointVector(turns_ + turns) : turns;
  return out;
}

namespace {
// a - b with the first `angles` entries moved by whole turns into about (-pi, pi]: the scan's
// cheap comparison (a rounding off the exact wrap; the projection's distance uses the exact one)
double squared_wrapped_distance(const JointVector& a, const JointVector& b, int angles) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    double d = a[i] - b[i];
    if (i < angles && !(d > -std::numbers::pi && d <= std::numbers::pi)) d -= kTwoPi * std::nearbyint(d / kTwoPi);
    sum += d * d;
  }
  return sum;
}
}  // namespace

SelfMotionPath::Projection SelfMotionPath::project(const JointVector& q) const {
  if (cut_) return uncut().project(q);
  const auto& P = s_->psi;
  const auto& Q = s_->q;
  // the nearest sample (to q less the turns: the stored samples have none)
  const JointVector unturned = turns_.size() != 0 ? JointVector(q - turns_) : q;
  size_t best = 0;
  double best_squared = squared_wrapped_distance(unturned, Q[0], angle_coordinates_);
  for (size_t i = 1; i < Q.size(); ++i) {
    const double d = squared_wrapped_distance(unturned, Q[i], angle_coordinates_);
    if (d < best_squared) best_squared = d, best = i;
  }
  const double best_d = distance(unturned, Q[best]);
  // refine on the neighbouring segments [a0, b0] (this path's psi); a closed path continues across
  // its seam, where the neighbouring segment is at the other end
  const size_t last = P.size() - 1;
  const double a0 = (best > 0 ? P[best - 1] : (closed_ ? P[0] - (P[last] - P[last - 1]) : P[0])) - origin_;
  const double b0 = (best < last ? P[best + 1] : (closed_ ? P[last] + (P[1] - P[0]) : P[last])) - origin_;
  // q's whole turns against the nearest sample: d(psi) = q - turns - q(psi) is smooth on [a0, b0]
  JointVector target = q;
  for (int i = 0; i < angle_coordinates_; ++i) target[i] -= kTwoPi * std::nearbyint((unturned[i] - Q[best][i]) / kTwoPi);
  // g(psi) = d/dpsi 1/2 |d|^2 = -d . q'(psi), g' = |q'|^2 - d . q''. The nearest sample's g says
  // on which side the distance falls; there a sign change of g brackets the minimum, found by a
  // safeguarded Newton iteration (bisection where Newton leaves the bracket or shrinks it too
  // slowly); without one the side's far end is the nearer (the distance falls all the way).
  auto g = [&](double psi, double* slope) {
    const JointVector d = target - configuration(psi);
    const JointVector dq = derivative(psi);
    if (slope) *slope = dq.squaredNorm() - d.dot(second_derivative(psi));
    return -d.dot(dq);
  };
  Projection p;
  const double centre = P[best] - origin_, g_centre = g(centre, nullptr);
  p.psi = centre;
  if (g_centre != 0.0) {
    const double end = g_centre > 0.0 ? a0 : b0;
    const double g_end = end == centre ? g_centre : g(end, nullptr);
    if ((g_end > 0.0) == (g_centre > 0.0)) {
      p.psi = end;
    } else {
      double lo = g_centre > 0.0 ? end : centre, hi = g_centre > 0.0 ? centre : end;  // g(lo) < 0 < g(hi)
      double x = 0.5 * (lo + hi), slope = 0.0, step_before = hi - lo, step = step_before;
      double gx = g(x, &slope);
      for (int it = 0; it < 100 && gx != 0.0; ++it) {
        if (gx < 0.0) lo = x; else hi = x;
        const double newton = slope > 0.0 ? x - gx / slope : lo - 1.0;  // (no Newton step where g' <= 0)
        if (newton > lo && newton < hi && std::abs(newton - x) < 0.5 * std::abs(step_before)) {
          step_before = step, step = newton - x, x = newton;
        } else {
          step_before = step, step = 0.5 * (hi - lo), x = lo + step;
        }
        if (std::abs(step) <= 1e-15 * std::max(1.0, std::abs(x))) break;
        gx = g(x, &slope);
      }
      p.psi = x;
    }
  }
  p.distance = distance(q, configuration(p.psi));
  if (best_d < p.distance) p.psi = centre, p.distance = best_d;
  return p;
}

}  // namespace bb::selfmotion
