#include "arms/planar_3r_vsa/rikc_self_motion_manifolds.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "core/angles.hpp"

namespace bb::arms {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSingularDeterminant = 1e-14;  // |det| of the unit-column system: on an alignment
constexpr double kDexterousMargin = 1e-9;       // |p| this close to the sheet's rim is refused
constexpr double kBoundTolerance = 1e-13;       // a feasible bound located to this in psi
constexpr int kAlignmentApproach = 30;          // an end sample's path followed to 2^-30 of the sample spacing

// The two-link inverse kinematics: links a, b reaching v, the relative angle of sign `sign`.
void two_link(double a, double b, const Vector2& v, int sign, double& first, double& second) {
  const double d = v.norm();
  const double c = std::clamp((d * d - a * a - b * b) / (2 * a * b), -1.0, 1.0);
  second = sign * std::acos(c);
  first = std::atan2(v.y(), v.x()) - std::atan2(b * std::sin(second), a + b * std::cos(second));
}

// Elbow up is sin q_p2 < 0.
int elbow_sign(Elbow elbow) { return elbow == Elbow::kUp ? -1 : 1; }

// The identification number of the manifold between two alignment cases (Fig. 4.4): {a+, b+} 1,
// {b+, a-} 2, {a-, b-} 3, {b-, a+} 4; 4 more elbow down.
int identification_number(TwistAlignment a, TwistAlignment b, Elbow elbow) {
  const int i = static_cast<int>(a), j = static_cast<int>(b);
  const int lo = std::min(i, j), hi = std::max(i, j);
  const int base = (lo == 0 && hi == 3) ? 4 : hi;  // {0,1} -> 1, {1,2} -> 2, {2,3} -> 3, {0,3} -> 4
  return base + (elbow == Elbow::kDown ? 4 : 0);
}

// sort(t t^T) of the twist t = Omega r, Omega = [[0,-1],[1,0]]: t = (-r_y, r_x).
Eigen::Vector3d sorted_twist_square(const Vector2& r) { return {r.y() * r.y(), -r.x() * r.y(), r.x() * r.x()}; }

}  // namespace

std::string to_string(Elbow elbow) { return elbow == Elbow::kUp ? "up" : "down"; }

std::string to_string(TwistAlignment alignment) {
  switch (alignment) {
    case TwistAlignment::kAPlus: return "a+";
    case TwistAlignment::kBPlus: return "b+";
    case TwistAlignment::kAMinus: return "a-";
    case TwistAlignment::kBMinus: return "b-";
  }
  return "?";
}

RikcSelfMotionManifolds::RikcSelfMotionManifolds(rikc::PlanarChain chain) : chain_(std::move(chain)) {
  if (chain_.kinematic_joints() != 3 || !chain_.has_vsa())
    throw InvalidInput("RIKC manifolds: need a 3-joint chain with VSAs, got " + std::to_string(chain_.kinematic_joints()) +
                       " joints" + (chain_.has_vsa() ? " with VSAs" : " without VSAs"));
  l1_ = chain_.link_length(0);
  l2_ = chain_.link_length(1);
  l3_ = chain_.link_length(2);
  inner_ = std::abs(l1_ - l2_) + l3_;
  outer_ = l1_ + l2_ - l3_;
  if (!(l3_ < std::min(l1_, l2_)))
    throw InvalidInput("RIKC manifolds: link 3 must be shorter than links 1 and 2 (l3 = " + std::to_string(l3_) +
                       "), else no tip point lets it turn fully (no dexterous W-sheet, Sec. 4.2.2)");
}

bool RikcSelfMotionManifolds::dexterous(const Vector2& p) const {
  const double r = p.norm();
  return r > inner_ + kDexterousMargin && r < outer_ - kDexterousMargin;
}

void RikcSelfMotionManifolds::require_dexterous(const Vector2& p, double t) const {
  if (dexterous(p)) return;
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "RIKC manifolds: the task point%s (%.6g, %.6g) lies outside the dexterous W-sheet (|p| = %.6g, needs "
                "%.6g < |p| < %.6g): link 3 cannot turn fully there and the twist alignment cases differ (Sec. 4.2.2); "
                "not supported",
                t >= 0.0 ? (" at t = " + std::to_string(t)).c_str() : "", p.x(), p.y(), p.norm(), inner_, outer_);
  throw InvalidInput(buf);
}

void RikcSelfMotionManifolds::kinematic_configuration(const Vector2& p, Elbow elbow, double psi, Eigen::Vector3d& q_p,
                                                      Eigen::Vector3d* dq_p) const {
  const Vector2 u(std::cos(psi), std::sin(psi));
  const Vector2 w = p - l3_ * u;
  two_link(l1_, l2_, w, elbow_sign(elbow), q_p[0], q_p[1]);
  q_p[2] = wrap_angle(psi - q_p[0] - q_p[1]);
  if (!dq_p) return;
  const double s1 = std::sin(q_p[0]), c1 = std::cos(q_p[0]);
  const double s12 = std::sin(q_p[0] + q_p[1]), c12 = std::cos(q_p[0] + q_p[1]);
  Eigen::Matrix2d J;
  J << -l1_ * s1 - l2_ * s12, -l2_ * s12, l1_ * c1 + l2_ * c12, l2_ * c12;
  const Eigen::Vector2d dw(l3_ * u.y(), -l3_ * u.x());  // dw/dpsi
  const Eigen::Vector2d d12 = J.inverse() * dw;
  *dq_p << d12[0], d12[1], 1.0 - d12[0] - d12[1];
}

Eigen::Vector3d RikcSelfMotionManifolds::alignment_configuration(const Vector2& p, Elbow elbow,
                                                                 TwistAlignment alignment) const {
  const int sign = elbow_sign(elbow);
  Eigen::Vector3d q;
  switch (alignment) {
    case TwistAlignment::kAPlus:  // q_p3 = 0: links 2 and 3 one link of length l2 + l3
      two_link(l1_, l2_ + l3_, p, sign, q[0], q[1]);
      q[2] = 0.0;
      break;
    case TwistAlignment::kAMinus:  // q_p3 = pi: links 2 and 3 one link of length l2 - l3 > 0 (the constructor)
      two_link(l1_, l2_ - l3_, p, sign, q[0], q[1]);
      q[2] = kPi;
      break;
    case TwistAlignment::kBPlus:
    case TwistAlignment::kBMinus: {  // link 3 along p, outward (b+) or inward (b-)
      const double psi = std::atan2(p.y(), p.x()) + (alignment == TwistAlignment::kBPlus ? 0.0 : kPi);
      kinematic_configuration(p, elbow, psi, q);
      break;
    }
  }
  return q;
}

std::array<RikcManifold, 4> RikcSelfMotionManifolds::manifolds(const Vector2& p, Elbow elbow) const {
  require_dexterous(p, -1.0);
  std::array<std::pair<double, TwistAlignment>, 4> cases;
  double psi_a = 0.0;
  for (int c = 0; c < 4; ++c) {
    const auto alignment = static_cast<TwistAlignment>(c);
    const Eigen::Vector3d q = alignment_configuration(p, elbow, alignment);
    const double psi = wrap_angle(q.sum());
    if (c == 0) psi_a = psi;
    cases[static_cast<size_t>(c)] = {c == 0 ? 0.0 : wrap_to_period(psi - psi_a, kTwoPi), alignment};
  }
  std::sort(cases.begin(), cases.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (int c = 0; c < 4; ++c) {
    const bool is_a = cases[static_cast<size_t>(c)].second == TwistAlignment::kAPlus ||
                      cases[static_cast<size_t>(c)].second == TwistAlignment::kAMinus;
    if (is_a != (c % 2 == 0))
      throw InvalidInput("RIKC manifolds: the twist alignments of the elbow-" + to_string(elbow) +
                         " manifold do not alternate a, b, a, b at the tip point (" + std::to_string(p.x()) + ", " +
                         std::to_string(p.y()) + ")");
  }
  std::array<RikcManifold, 4> out;
  for (int c = 0; c < 4; ++c) {
    const auto& lo = cases[static_cast<size_t>(c)];
    const auto& hi = cases[static_cast<size_t>((c + 1) % 4)];
    RikcManifold& m = out[static_cast<size_t>(c)];
    m.elbow = elbow;
    m.lower = lo.second;
    m.upper = hi.second;
    m.psi_lower = psi_a + lo.first;
    m.psi_upper = psi_a + (c == 3 ? kTwoPi : hi.first);
    m.id = identification_number(lo.second, hi.second, elbow);
  }
  return out;
}

int manifold_containing(const std::array<RikcManifold, 4>& ms, double psi) {
  const double d = ms[0].psi_lower + wrap_to_period(psi - ms[0].psi_lower, kTwoPi);
  for (const auto& m : ms)
    if (d < m.psi_upper) return m.id;
  return ms[3].id;
}

int RikcSelfMotionManifolds::manifold_id(const Vector2& p, Elbow elbow, double psi) const {
  return manifold_containing(manifolds(p, elbow), psi);
}

RikcManifold RikcSelfMotionManifolds::manifold(const Vector2& p, int id) const {
  if (id < 1 || id > 8) throw InvalidInput("RIKC manifolds: identification number " + std::to_string(id) + " not in 1..8");
  for (const auto& m : manifolds(p, id <= 4 ? Elbow::kUp : Elbow::kDown))
    if (m.id == id) return m;
  throw InvalidInput("RIKC manifolds: no manifold " + std::to_string(id));  // unreachable: every pair occurs
}

std::array<Vector2, 3> RikcSelfMotionManifolds::moment_arms(const Eigen::Vector3d& q_p) const {
  const double s1 = q_p[0], s12 = s1 + q_p[1], s123 = s12 + q_p[2];
  std::array<Vector2, 3> r;
  r[2] = l3_ * Vector2(std::cos(s123), std::sin(s123));
  r[1] = l2_ * Vector2(std::cos(s12), std::sin(s12)) + r[2];
  r[0] = l1_ * Vector2(std::cos(s1), std::sin(s1)) + r[1];
  return r;
}

double RikcSelfMotionManifolds::compliance_synthesis(const Eigen::Vector3d& q_p, const Eigen::Matrix2d& C,
                                                     Eigen::Vector3d& q_c, const Eigen::Vector3d* dq_p,
                                                     Eigen::Vector3d* dq_c) const {
  const auto [r1, r2, r3] = moment_arms(q_p);
  Eigen::Matrix3d A;
  A.col(0) = sorted_twist_square(r1);
  A.col(1) = sorted_twist_square(r2);
  A.col(2) = sorted_twist_square(r3);
  const double det = A.determinant() / (A.col(0).norm() * A.col(1).norm() * A.col(2).norm());
  if (std::abs(det) < kSingularDeterminant) return det;
  const Eigen::Matrix3d Ainv = A.inverse();
  q_c = Ainv * Eigen::Vector3d(C(0, 0), C(0, 1), C(1, 1));  // (2.14) solved
  if (dq_p && dq_c) {
    // d r_j / d q_k = Omega r_max(j,k) (docs/errata.md §1)
    const Eigen::Vector3d& d = *dq_p;
    auto omega = [](const Vector2& r) { return Vector2(-r.y(), r.x()); };
    const Vector2 dr1 = omega(r1 * d[0] + r2 * d[1] + r3 * d[2]);
    const Vector2 dr2 = omega(r2 * (d[0] + d[1]) + r3 * d[2]);
    const Vector2 dr3 = omega(r3 * (d[0] + d[1] + d[2]));
    auto dsorted = [](const Vector2& r, const Vector2& dr) {
      return Eigen::Vector3d(2 * r.y() * dr.y(), -(dr.x() * r.y() + r.x() * dr.y()), 2 * r.x() * dr.x());
    };
    Eigen::Matrix3d dA;
    dA.col(0) = dsorted(r1, dr1);
    dA.col(1) = dsorted(r2, dr2);
    dA.col(2) = dsorted(r3, dr3);
    *dq_c = -Ainv * (dA * q_c);
  }
  return det;
}

bool RikcSelfMotionManifolds::configuration(const TaskVector& x, Elbow elbow, double psi, JointVector& q,
                                            JointVector* dq) const {
  const Vector2 p(x[0], x[1]);
  Eigen::Matrix2d C;
  C << x[2], x[3], x[3], x[4];
  Eigen::Vector3d q_p, dq_p, q_c, dq_c;
  kinematic_configuration(p, elbow, psi, q_p, dq ? &dq_p : nullptr);
  const double det = compliance_synthesis(q_p, C, q_c, dq ? &dq_p : nullptr, dq ? &dq_c : nullptr);
  if (std::abs(det) < kSingularDeterminant) return false;
  q.resize(6);
  q << q_p, q_c;
  if (dq) {
    dq->resize(6);
    *dq << dq_p, dq_c;
  }
  return true;
}

std::optional<Elbow> RikcSelfMotionManifolds::elbow_of(const Vector2& p, const Eigen::Vector3d& q_p, double tol) const {
  const double psi = q_p.sum();
  for (const Elbow elbow : {Elbow::kUp, Elbow::kDown}) {
    Eigen::Vector3d q;
    kinematic_configuration(p, elbow, psi, q);
    double d = 0.0;
    for (int j = 0; j < 3; ++j) d = std::max(d, std::abs(wrap_angle(q[j] - q_p[j])));
    if (d < tol) return elbow;
  }
  return std::nullopt;
}

bool RikcSelfMotionManifolds::within_limits(const JointVector& q) const {
  for (int i = 0; i < 6; ++i)
    if (!(q[i] >= chain_.lower_limit(i) && q[i] <= chain_.upper_limit(i))) return false;
  return true;
}

std::vector<RikcFeasiblePath> RikcSelfMotionManifolds::feasible_paths(const TaskVector& x, int samples_per_manifold) const {
  if (samples_per_manifold < 8)
    throw InvalidInput("RIKC manifolds: samples per manifold must be at least 8, got " + std::to_string(samples_per_manifold));
  const Vector2 p(x[0], x[1]);
  require_dexterous(p, -1.0);
  const int n = samples_per_manifold;
  // status of coordinate c: -1 below its lower limit, 0 within, +1 above the upper
  auto status = [&](const JointVector& q, int c) {
    return q[c] < chain_.lower_limit(c) ? -1 : (q[c] > chain_.upper_limit(c) ? 1 : 0);
  };
  std::vector<RikcFeasiblePath> out;
  for (const Elbow elbow : {Elbow::kUp, Elbow::kDown}) {
    for (const RikcManifold& m : manifolds(p, elbow)) {
      const double h = (m.psi_upper - m.psi_lower) / n;
      auto coordinate_at = [&](double psi, int c) {
        JointVector q;
        if (!configuration(x, elbow, psi, q)) return std::numeric_limits<double>::quiet_NaN();
        return q[c];
      };
      // the bound between samples a (status sa) and b: the first (or last) limit crossing in between
      auto locate = [&](double a, double b, const JointVector& q_out, bool first) {
        RikcPathBound bound;
        bound.psi = first ? b : a;
        for (int c = 0; c < 6; ++c) {
          const int s = status(q_out, c);
          if (s == 0) continue;
          const double limit = s < 0 ? chain_.lower_limit(c) : chain_.upper_limit(c);
          boost::uintmax_t iterations = 200;
          const auto [lo, hi] = boost::math::tools::toms748_solve(
              [&](double psi) { return coordinate_at(psi, c) - limit; }, a, b,
              [](double u, double v) { return std::abs(v - u) < kBoundTolerance; }, iterations);
          const double root = 0.5 * (lo + hi);
          if (first ? root < bound.psi : root > bound.psi) bound = {root, c, s > 0};
        }
        return bound;
      };
      // a feasible end sample: the path reaches the alignment only at a coregular value, where q_c
      // stays finite; otherwise a limit is crossed between the sample and the alignment
      auto toward_alignment = [&](double end, double from) {
        double inner = from;
        for (int k = 1; k <= kAlignmentApproach; ++k) {
          const double psi = end + (from - end) * std::ldexp(1.0, -k);
          JointVector q;
          if (!configuration(x, elbow, psi, q)) break;
          if (!within_limits(q)) return locate(std::min(psi, inner), std::max(psi, inner), q, psi > inner);
          inner = psi;
        }
        return RikcPathBound{end, -1, false};
      };
      bool inside = false, prev_defined = false;
      RikcFeasiblePath current;
      double psi_prev = m.psi_lower;
      JointVector q_prev;
      for (int j = 0; j < n; ++j) {
        const double psi = m.psi_lower + (j + 0.5) * h;
        JointVector q;
        const bool defined = configuration(x, elbow, psi, q);
        const bool ok = defined && within_limits(q);
        if (ok && !inside) {
          current = RikcFeasiblePath{m.id, elbow, {}, {}};
          // from the alignment itself when the first sample (or the one before, undefined) is feasible
          current.lower = (j == 0 || !prev_defined) ? toward_alignment(m.psi_lower, psi) : locate(psi_prev, psi, q_prev, false);
          inside = true;
        } else if (!ok && inside) {
          current.upper = defined ? locate(psi_prev, psi, q, true) : RikcPathBound{psi, -1, false};
          out.push_back(current);
          inside = false;
        }
        psi_prev = psi;
        q_prev = q;
        prev_defined = defined;
      }
      if (inside) {
        current.upper = toward_alignment(m.psi_upper, m.psi_lower + (n - 0.5) * h);
        out.push_back(current);
      }
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.manifold < b.manifold; });
  return out;
}

double RikcSelfMotionManifolds::length(const TaskVector& x, const RikcFeasiblePath& path, rikc::Criterion criterion,
                                       int pieces) const {
  if (pieces < 1) throw InvalidInput("RIKC manifolds: length needs at least one piece");
  auto speed = [&](double psi) {
    JointVector q, dq;
    if (!configuration(x, path.elbow, psi, q, &dq)) return 0.0;
    JointMatrix W;
    rikc::weighting_matrix(chain_, criterion, q, W);
    return std::sqrt(dq.dot(W * dq));
  };
  const double a = path.lower.psi, b = path.upper.psi, h = (b - a) / pieces;
  double sum = 0.0;
  for (int k = 0; k < pieces; ++k)  // adaptive: the speed is steep where a compliance nears its lower limit
    sum += boost::math::quadrature::gauss_kronrod<double, 15>::integrate(speed, a + k * h, a + (k + 1) * h, 10, 1e-10);
  return sum;
}

}  // namespace bb::arms
