#include "arms/planar_3r/planar_three_r_bifurcations.hpp"

#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <numbers>

#include "rikc/task_space.hpp"
#include "arms/planar_3r/four_bar_self_motion.hpp"

namespace bb::arms {

using roadmap::CoregularValue;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRadiusTolerance = 1e-9;

// rho with |rho - c| in [lo, hi], rho >= 0.
std::vector<std::array<double, 2>> ring_solutions(double c, double lo, double hi) {
  std::vector<std::array<double, 2>> out;
  for (const auto& [a, b] : {std::array<double, 2>{c + lo, c + hi}, std::array<double, 2>{c - hi, c - lo}}) {
    const double a0 = std::max(a, 0.0);
    if (b > a0 + kRadiusTolerance) out.push_back({a0, b});
  }
  return out;
}

// The two-link inverse kinematics: link lengths a, b reaching v; the relative angle has sign elbow.
void two_link(double a, double b, const Vector2& v, int elbow, double& first, double& second) {
  const double d = v.norm();
  const double c = std::clamp((d * d - a * a - b * b) / (2 * a * b), -1.0, 1.0);
  second = elbow * std::acos(c);
  first = std::atan2(v.y(), v.x()) - std::atan2(b * std::sin(second), a + b * std::cos(second));
}

}  // namespace

PlanarThreeRBifurcations::PlanarThreeRBifurcations(const rikc::PlanarChain& chain, const rikc::TaskSpace& space) {
  if (chain.kinematic_joints() != 3 || chain.has_vsa())
    throw InvalidInput("roadmap: the planar 3R bifurcation model needs a rigid 3-joint chain, got " +
                       std::to_string(chain.kinematic_joints()) + " joints" + (chain.has_vsa() ? " with VSAs" : ""));
  if (space.kind != rikc::TaskKind::kParticlePlanar || space.compliance)
    throw InvalidInput("roadmap: the planar 3R bifurcation model needs a particle_planar task without compliance");
  l1_ = chain.link_length(0);
  l2_ = chain.link_length(1);
  l3_ = chain.link_length(2);
  const std::array<double, 3> signed_sum{l1_ - l2_ - l3_, l1_ - l2_ + l3_, l1_ + l2_ - l3_};
  const double reach = l1_ + l2_ + l3_;
  const double inner = std::max({0.0, 2 * l1_ - reach, 2 * l2_ - reach, 2 * l3_ - reach});
  std::vector<double> bounds{inner, reach};
  for (int c = 0; c < 3; ++c) {
    radius_[c] = std::abs(signed_sum[c]);
    coregular_[c] = radius_[c] > inner + kRadiusTolerance && radius_[c] < reach - kRadiusTolerance;
    if (!coregular_[c]) continue;
    for (const double b : bounds)
      if (std::abs(b - radius_[c]) < kRadiusTolerance)
        throw InvalidInput("roadmap: coregular values d" + std::to_string(c + 1) +
                           " coincides with another (degenerate link lengths)");
    bounds.push_back(radius_[c]);
  }
  std::sort(bounds.begin(), bounds.end());
  for (size_t i = 0; i + 1 < bounds.size(); ++i) {
    sheets_.push_back({bounds[i], bounds[i + 1]});
    const double r = 0.5 * (bounds[i] + bounds[i + 1]);
    manifolds_.push_back(static_cast<int>(arms::FourBarSelfMotion(l1_, l2_, l3_, Vector2(r, 0.0)).manifolds().size()));
  }
  // the connection family of each sheet: the one whose range of |p| is the sheet
  for (const auto& s : sheets_) {
    std::optional<Family> found;
    for (const int sigma : {1, -1}) {
      const double L = l2_ + sigma * l3_;
      const std::array<std::pair<int, std::vector<std::array<double, 2>>>, 3> ranges{{
          {12, ring_solutions(sigma * l1_, std::abs(l2_ - l3_), l2_ + l3_)},
          {23, ring_solutions(0.0, std::abs(l1_ - std::abs(L)), l1_ + std::abs(L))},
          {13, ring_solutions(sigma * l3_, std::abs(l1_ - l2_), l1_ + l2_)},
      }};
      for (const auto& [pair, intervals] : ranges)
        for (const auto& iv : intervals)
          if (!found && std::abs(iv[0] - s[0]) < kRadiusTolerance && std::abs(iv[1] - s[1]) < kRadiusTolerance)
            found = Family{pair, sigma};
    }
    families_.push_back(found);
  }
}

std::vector<CoregularValue> PlanarThreeRBifurcations::coregular_values(const rikc::TaskManipulationPath& task) const {
  constexpr int kSamples = 4000;
  auto radius = [&](double t) {
    TaskVector x;
    task.evaluate(t, x);
    return x.head<2>().norm();
  };
  std::vector<double> r(kSamples + 1);
  for (int i = 0; i <= kSamples; ++i) r[i] = radius(static_cast<double>(i) / kSamples);
  std::vector<CoregularValue> out;
  for (int c = 0; c < 3; ++c) {
    if (!coregular_[c]) continue;
    const double d = radius_[c];
    const bool start_on = std::abs(r[0] - d) < 1e-9, end_on = std::abs(r[kSamples] - d) < 1e-9;
    if (start_on) out.push_back({0.0, c});
    for (int i = 1; i <= kSamples; ++i) {
      if ((i == 1 && start_on) || (i == kSamples && end_on)) continue;
      const double h0 = r[i - 1] - d, h = r[i] - d;
      const double t = static_cast<double>(i) / kSamples;
      if ((h0 < 0) != (h < 0)) {
        boost::uintmax_t iterations = 100;
        const auto [a, b] = boost::math::tools::toms748_solve([&](double s) { return radius(s) - d; },
                                                              t - 1.0 / kSamples, t, h0, h,
                                                              boost::math::tools::eps_tolerance<double>(50), iterations);
        out.push_back({0.5 * (a + b), c});
      } else if (i < kSamples) {
        // a local minimum of |(|p| - d)| close to zero without a sign change: a tangency
        const double h1 = r[i + 1] - d;
        if ((h1 < 0) == (h < 0) && std::abs(h) < std::abs(h0) && std::abs(h) <= std::abs(h1) && std::abs(h) < 1e-6)
          throw InvalidInput("task: touches the coregular value d" + std::to_string(c + 1) + " = " + std::to_string(d) +
                             " at t = " + std::to_string(t) + " without crossing it; the roadmap needs transversal crossings");
      }
    }
    if (end_on) out.push_back({1.0, c});
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
  return out;
}

int PlanarThreeRBifurcations::sheet(const TaskVector& x) const {
  const double r = x.head<2>().norm();
  for (size_t i = 0; i < sheets_.size(); ++i)
    if (r >= sheets_[i][0] && r <= sheets_[i][1]) return static_cast<int>(i);
  throw InvalidInput("task point at |p| = " + std::to_string(r) + " is outside the workspace [" +
                     std::to_string(sheets_.front()[0]) + ", " + std::to_string(sheets_.back()[1]) + "]");
}

void PlanarThreeRBifurcations::check_sheet(int s) const {
  if (s < 0 || s >= static_cast<int>(sheets_.size())) throw InvalidInput("roadmap: no W-sheet " + std::to_string(s));
}

int PlanarThreeRBifurcations::manifold_count(int s) const {
  check_sheet(s);
  return manifolds_[static_cast<size_t>(s)];
}

std::optional<PlanarThreeRBifurcations::Family> PlanarThreeRBifurcations::family(int s) const {
  check_sheet(s);
  return families_[static_cast<size_t>(s)];
}

JointVector PlanarThreeRBifurcations::singular_configuration(const TaskVector& x, int c) const {
  if (c < 0 || c > 2) throw InvalidInput("roadmap: no coregular condition " + std::to_string(c));
  const std::array<double, 3> signed_sum{l1_ - l2_ - l3_, l1_ - l2_ + l3_, l1_ + l2_ - l3_};
  const double alpha = std::atan2(x[1], x[0]);
  JointVector q(3);
  q << wrap_angle(signed_sum[c] > 0 ? alpha : alpha + kPi), c == 2 ? 0.0 : kPi, c == 0 ? 0.0 : kPi;
  return q;
}

int PlanarThreeRBifurcations::connection_paths(int s) const { return family(s) ? 2 : 0; }

JointVector PlanarThreeRBifurcations::connection_configuration(int s, int path, const TaskVector& x) const {
  const auto f = family(s);
  if (!f) throw InvalidInput("roadmap: W-sheet " + std::to_string(s + 1) + " of this planar 3R has no singularity connection path");
  if (path != 0 && path != 1) throw InvalidInput("roadmap: connection path " + std::to_string(path) + " (0 or 1)");
  const int elbow = path == 0 ? 1 : -1;
  const Vector2 p = x.head<2>();
  const double rho = p.norm(), alpha = std::atan2(p.y(), p.x());
  const Vector2 u(std::cos(alpha), std::sin(alpha));
  const double flip = f->sigma < 0 ? kPi : 0.0;
  JointVector q(3);
  if (f->pair == 12) {  // link 1 along sigma p; (l2, l3) reach the rest
    q[0] = alpha + flip;
    double s2 = 0.0, q3 = 0.0;
    two_link(l2_, l3_, (rho - f->sigma * l1_) * u, elbow, s2, q3);
    q[1] = s2 - q[0];
    q[2] = q3;
  } else if (f->pair == 23) {  // q3 = 0 or pi: (l1, |l2 + sigma l3|) reach p
    const double L = l2_ + f->sigma * l3_;
    double q1 = 0.0, q2p = 0.0;
    two_link(l1_, std::abs(L), p, elbow, q1, q2p);
    q[0] = q1;
    q[1] = q2p - (L < 0 ? kPi : 0.0);
    q[2] = flip;
  } else {  // link 3 along sigma p; (l1, l2) reach the wrist
    double q1 = 0.0, q2 = 0.0;
    two_link(l1_, l2_, (rho - f->sigma * l3_) * u, elbow, q1, q2);
    q[0] = q1;
    q[1] = q2;
    q[2] = alpha + flip - q1 - q2;
  }
  for (int i = 0; i < 3; ++i) q[i] = wrap_angle(q[i]);
  return q;
}

double PlanarThreeRBifurcations::connection_function(int s, const TaskVector& x, const JointVector& q,
                                                     JointVector* gradient) const {
  const auto f = family(s);
  if (!f) throw InvalidInput("roadmap: W-sheet " + std::to_string(s + 1) + " of this planar 3R has no singularity connection path");
  const double alpha = std::atan2(x[1], x[0]);
  const double flip = f->sigma < 0 ? kPi : 0.0;
  if (gradient) gradient->setZero(3);
  double g = 0.0;
  if (f->pair == 12) {
    g = q[0] - alpha - flip;
    if (gradient) (*gradient)[0] = 1.0;
  } else if (f->pair == 23) {
    g = q[2] - flip;
    if (gradient) (*gradient)[2] = 1.0;
  } else {
    g = q[0] + q[1] + q[2] - alpha - flip;
    if (gradient) gradient->setOnes(3);
  }
  return wrap_angle(g);
}

int PlanarThreeRBifurcations::connection_path_of(int s, const TaskVector& x, const JointVector& q) const {
  const auto f = family(s);
  if (!f) throw InvalidInput("roadmap: W-sheet " + std::to_string(s + 1) + " of this planar 3R has no singularity connection path");
  (void)x;
  double elbow = 0.0;
  if (f->pair == 12) elbow = wrap_angle(q[2]);
  else if (f->pair == 23) elbow = wrap_angle(q[1] + (l2_ + f->sigma * l3_ < 0 ? kPi : 0.0));
  else elbow = wrap_angle(q[1]);
  return elbow > 0 ? 0 : 1;
}

}  // namespace bb::arms
