#include "selfmotion/self_motion_tracer.hpp"

#include <algorithm>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <numbers>

#include "rikc/forward_map.hpp"
#include "rikc/jacobian_singular_values.hpp"

namespace bb::selfmotion {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
double sign_of(double v) { return v >= 0.0 ? 1.0 : -1.0; }
}  // namespace

void TraceOptions::validate() const {
  auto positive = [](double v, const char* key) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw InvalidInput(std::string("selfmotion.") + key + ": expected a positive number, got " + std::to_string(v));
  };
  positive(initial_step, "initial_step");
  positive(max_step, "max_step");
  positive(min_step, "min_step");
  positive(relative_tolerance, "relative_tolerance");
  positive(absolute_tolerance, "absolute_tolerance");
  positive(newton_tolerance, "newton_tolerance");
  positive(max_turn, "max_turn");
  positive(max_arc_length, "max_arc_length");
  positive(closure_tolerance, "closure_tolerance");
  positive(location_tolerance, "location_tolerance");
  positive(singular_tolerance, "singular_tolerance");
  if (max_newton_iterations < 1) throw InvalidInput("selfmotion.max_newton_iterations: expected at least 1");
  if (max_steps < 1) throw InvalidInput("selfmotion.max_steps: expected at least 1");
}

SelfMotionTracer::SelfMotionTracer(const rikc::PlanarChain& chain, rikc::TaskSpace space, TraceOptions options)
    : chain_(chain), space_(space), options_(options) {
  options_.validate();
  rikc::check_compatible(chain_, space_);
  if (chain_.joint_coordinates() - space_.dim() != 1)
    throw InvalidInput("selfmotion: self-motion paths need one degree of redundancy, the chain has " +
                       std::to_string(chain_.joint_coordinates() - space_.dim()));
  if (rikc::constant_weight(chain_, options_.criterion)) {
    rikc::weighting_matrix(chain_, options_.criterion, JointVector::Zero(chain_.joint_coordinates()), W_);
    weight_llt_.compute(W_);
    constant_weight_ = weight_llt_.info() == Eigen::Success;
    const JointMatrix L = weight_llt_.matrixL();
    diagonal_weight_ = constant_weight_ && L.isDiagonal(0.0);
    weight_root_ = L.diagonal();
  }
}

void SelfMotionTracer::map_at(const JointVector& q) {
  if (mapped_ && q.size() == mapped_q_.size() && q == mapped_q_) return;
  rikc::forward_map(chain_, space_, q, fx_, &J_);
  mapped_q_ = q;
  mapped_ = true;
}

namespace {
// The null vector of the m x (m + 1) matrix A = J W^-1/2 by its cofactors: c_i = (-1)^(m+i) det A_-i
// (A without column i) is orthogonal to every row of A (the expansion of det [A; a_r^T] = 0), and
// det [A; c^T] = |c|^2 > 0, so c / |c| is the unit null vector whose det [A; n^T] = |c| is positive
// (the orientation of the self-motion without a reference, (3.5)). One minor per column: a cross
// product for the planar 3R arm (m = 2), a small LU each for the VSA arms; false where c = 0
// (A rank-deficient: a singular configuration, no unique tangent).
bool null_cofactors(const BoundedMatrix<kMaxJointCoordinates, kMaxTaskCoordinates>& at, int n, JointVector& c) {
  const int m = n - 1;
  c.resize(n);
  if (m == 2) {
    c[0] = at(1, 0) * at(2, 1) - at(2, 0) * at(1, 1);
    c[1] = at(2, 0) * at(0, 1) - at(0, 0) * at(2, 1);
    c[2] = at(0, 0) * at(1, 1) - at(1, 0) * at(0, 1);
  } else {
    BoundedMatrix<kMaxTaskCoordinates, kMaxTaskCoordinates> minor(m, m);
    for (int i = 0; i < n; ++i) {
      for (int k = 0, col = 0; k < n; ++k)
        if (k != i) minor.col(col++) = at.row(k).transpose();
      const double d = minor.partialPivLu().determinant();
      c[i] = (m + i) % 2 == 0 ? d : -d;
    }
  }
  const double norm = c.norm();
  return norm > 0.0 && std::isfinite(norm);
}
}  // namespace

bool SelfMotionTracer::tangent(const JointVector& q, const JointVector* ref, JointVector& dq, double* test) {
  const int n = chain_.joint_coordinates();
  map_at(q);
  BoundedMatrix<kMaxJointCoordinates, kMaxTaskCoordinates> at = J_.transpose();
  JointVector c;
  if (diagonal_weight_) {
    // L = diag(sqrt(W_ii)): the triangular solves below reduce to these scalings, done as Eigen
    // does them (the matrix solve multiplies by the reciprocal, the vector solve divides), so the
    // tangent is the same to the bit
    for (int i = 0; i < n; ++i) at.row(i) *= 1.0 / weight_root_[i];  // (J W^-1/2)^T
    if (!null_cofactors(at, n, c)) return false;
    const double det = c.norm();
    dq = c / det;
    dq.array() /= weight_root_.array();  // W^-1/2 n  (3.5)
  } else {
    Eigen::LLT<JointMatrix> at_q;
    if (!constant_weight_) {
      rikc::weighting_matrix(chain_, options_.criterion, q, W_);
      at_q.compute(W_);
      if (at_q.info() != Eigen::Success) return false;
    }
    const Eigen::LLT<JointMatrix>& llt = constant_weight_ ? weight_llt_ : at_q;
    llt.matrixL().solveInPlace(at);  // (J W^-1/2)^T with W^1/2 = L^T
    if (!null_cofactors(at, n, c)) return false;  // dq untouched
    const double det = c.norm();  // det [J W^-1/2; n^T] for the unit null vector n = c / |c|
    dq = c / det;
    llt.matrixU().solveInPlace(dq);  // W^-1/2 n  (3.5)
  }
  const double det = c.norm();
  const double s = ref ? sign_of(dq.dot(*ref)) : 1.0;
  dq *= s;
  if (test) *test = s * det;
  return true;
}

bool SelfMotionTracer::correct(const TaskVector& x, JointVector& q) {
  JointVector delta;
  for (int it = 0;; ++it) {
    map_at(q);
    rikc::task_difference(space_, fx_, x, e_);
    const double err = e_.lpNorm<Eigen::Infinity>();
    if (err <= options_.newton_tolerance) return true;
    if (it == options_.max_newton_iterations) return err <= 1e-10;  // converged to rounding
    rikc::weighting_matrix(chain_, options_.criterion, q, W_);
    const auto info = pinv_.factor(J_, W_);
    if (!info.positive_definite_weight) return false;
    e_ = -e_;
    pinv_.solve(e_, delta);  // minimum-W-norm correction, orthogonal to the self-motion
    q += delta;
    if (!q.allFinite()) return false;
  }
}

double SelfMotionTracer::relative_smallest_singular(const JointVector& q) {
  map_at(q);
  return rikc::relative_smallest_singular_value(J_);
}

bool SelfMotionTracer::locate_singularity(const TaskVector& x, const JointVector& q_guess, JointVector& q_s) {
  const int n = chain_.joint_coordinates(), m = space_.dim();
  q_s = q_guess;
  map_at(q_s);
  const Eigen::JacobiSVD<TaskJacobian> svd0(J_, Eigen::ComputeFullU);
  TaskVector u = svd0.matrixU().col(m - 1);
  Eigen::MatrixXd G(n + m + 1, n + m);
  Eigen::VectorXd F(n + m + 1);
  TaskJacobian Jp, Jm;
  TaskVector xp;
  for (int it = 0; it < 30; ++it) {
    map_at(q_s);
    rikc::task_difference(space_, fx_, x, e_);
    F.head(m) = e_;
    F.segment(m, n) = J_.transpose() * u;
    F[n + m] = u.squaredNorm() - 1.0;
    if (F.lpNorm<Eigen::Infinity>() < 1e-12) return true;
    G.setZero();
    G.topLeftCorner(m, n) = J_;
    const double h = 1e-6;
    for (int k = 0; k < n; ++k) {  // d(J^T u)/dq_k by central differences
      JointVector a = q_s, b = q_s;
      a[k] += h, b[k] -= h;
      rikc::forward_map(chain_, space_, a, xp, &Jp);
      rikc::forward_map(chain_, space_, b, xp, &Jm);
      G.block(m, k, n, 1) = (Jp - Jm).transpose() * u / (2.0 * h);
    }
    G.block(m, n, n, m) = J_.transpose();
    G.block(n + m, n, 1, m) = 2.0 * u.transpose();
    const Eigen::VectorXd step = G.colPivHouseholderQr().solve(-F);
    q_s += step.head(n);
    u += step.tail(m);
    if (!q_s.allFinite()) return false;
  }
  return F.lpNorm<Eigen::Infinity>() < 1e-10;
}

double SelfMotionTracer::limit_violation(const JointVector& q, int* coordinate, bool* upper) const {
  double worst = -kInf;
  for (int i = 0; i < q.size(); ++i) {
    const double lo = chain_.lower_limit(i) - q[i], hi = q[i] - chain_.upper_limit(i);
    if (lo > worst) worst = lo, *coordinate = i, *upper = false;
    if (hi > worst) worst = hi, *coordinate = i, *upper = true;
  }
  return worst;
}

SelfMotionTracer::Step SelfMotionTracer::advance(const TaskVector& x, const JointVector& q, const JointVector& ref,
                                                 double h, double* err_norm) {
  Step s;
  JointVector err;
  double unused = 0.0;
  const bool ok = stepper_.step(
      0.0, q, h, [&](double, const JointVector& y, JointVector& dy, double& rate) {
        rate = 0.0;
        return tangent(y, &ref, dy);
      },
      s.q, err, unused, &ref);
  if (err_norm) *err_norm = ok ? instant::DormandPrince<JointVector>::error_norm(q, s.q, err, options_.relative_tolerance,
                                                                                 options_.absolute_tolerance)
                               : kInf;
  if (!ok || (err_norm && *err_norm > 1.0)) return s;
  if (!correct(x, s.q)) return s;
  if (!tangent(s.q, &ref, s.dq, &s.test)) return s;
  const double c = s.dq.dot(ref) / (s.dq.norm() * ref.norm());
  if (err_norm && std::acos(std::clamp(c, -1.0, 1.0)) > options_.max_turn) {
    *err_norm = 2.0;  // turning too fast: a shorter step
    return s;
  }
  s.ok = true;
  return s;
}

SelfMotionTracer::Half SelfMotionTracer::trace_one(const TaskVector& x, const JointVector& q0, const JointVector& t0,
                                                   const TerminationCondition& termination, double max_arc_length,
                                                   const Prior* prior) {
  const int np = chain_.kinematic_joints();
  Half out;
  out.shift.setZero(q0.size());
  JointVector q = q0, dq = t0;
  double test = 0.0;
  if (!tangent(q, &t0, dq, &test)) {  // (try_trace checked the start's tangent)
    out.psi.push_back(0.0);
    out.q.push_back(q);
    out.dq.push_back(dq);
    out.stop.reason = StopReason::kFailed;
    return out;
  }
  double psi = 0.0, h = options_.initial_step, farthest = 0.0;
  // the previous accepted state, for locating a minimum of sigma_min that lies in the last step
  JointVector q_prev = prior ? prior->q : q, dq_prev = prior ? prior->dq : dq;
  double h_prev = prior ? prior->h : 0.0, sigma = relative_smallest_singular(q);
  double sigma_prev = prior ? relative_smallest_singular(prior->q) : sigma;
  out.psi.push_back(0.0);
  out.q.push_back(q);
  out.dq.push_back(dq);
  auto closure_g = [&](const JointVector& qq, const JointVector& dd) {
    return wrapped_difference(qq, q0, np).dot(dd);
  };
  // Bisection on the step length for a sign change of g over [0, h]; returns the bracket.
  auto locate = [&](double hi, auto&& g) {
    double lo = 0.0;
    Step s_lo, s_hi = advance(x, q, dq, hi, nullptr);
    const double g_lo = g(q, dq);
    s_lo.q = q, s_lo.dq = dq, s_lo.test = test, s_lo.ok = true;
    while (hi - lo > options_.location_tolerance) {
      const double mid = 0.5 * (lo + hi);
      Step s = advance(x, q, dq, mid, nullptr);
      if (!s.ok) break;
      if (sign_of(g(s.q, s.dq)) == sign_of(g_lo)) lo = mid, s_lo = s;
      else hi = mid, s_hi = s;
    }
    return std::pair{std::pair{lo, s_lo}, std::pair{hi, s_hi}};
  };

  for (int step = 0;; ++step) {
    if (termination.should_stop()) {
      out.stop.reason = StopReason::kTerminated;
      break;
    }
    const double remaining = max_arc_length - psi;
    if (remaining <= 1e-15 || step >= options_.max_steps) {
      out.stop.reason = StopReason::kMaxArcLength;
      break;
    }
    h = std::min({h, options_.max_step, remaining});
    if (h < options_.min_step) {
      out.stop.reason = StopReason::kFailed;
      break;
    }
    double en = kInf;
    const Step s = advance(x, q, dq, h, &en);
    if (!s.ok) {
      h *= std::isfinite(en) && en > 1.0 ? instant::DormandPrince<JointVector>::step_factor(en) : 0.5;
      continue;
    }
    // Events within this step: the earliest of limit, singularity, closure.
    double event_h = kInf;
    Step event_step;
    SelfMotionStop stop;
    int coordinate = -1;
    bool upper = false;
    if (limit_violation(s.q, &coordinate, &upper) > 0.0) {
      const int c = coordinate;
      const bool u = upper;
      auto g = [&](const JointVector& qq, const JointVector&) {
        return u ? qq[c] - chain_.upper_limit(c) : chain_.lower_limit(c) - qq[c];
      };
      const auto [lo, hi] = locate(h, g);
      event_h = lo.first, event_step = lo.second;
      event_step.q[c] = u ? chain_.upper_limit(c) : chain_.lower_limit(c);
      stop = SelfMotionStop{StopReason::kLimit, 0.0, c, u, 0.0};
    }
    const double sigma_new = relative_smallest_singular(s.q);
    const bool det_flip = sign_of(s.test) != sign_of(test);
    const bool sigma_min_passed = sigma_new > sigma && sigma < sigma_prev && sigma < options_.singular_tolerance;
    if (det_flip || sigma_min_passed) {
      // the minimum of sigma over the last two steps, by golden-section search from q_prev
      const double span = h_prev + h;
      auto sigma_at = [&](double a) {
        const Step st = advance(x, q_prev, dq_prev, a, nullptr);
        return std::pair{st.ok ? relative_smallest_singular(st.q) : kInf, st};
      };
      constexpr double kGolden = 0.6180339887498949;
      double a = 0.0, b = span, c = b - kGolden * (b - a), d = a + kGolden * (b - a);
      auto fc = sigma_at(c), fd = sigma_at(d);
      while (b - a > options_.location_tolerance) {
        if (fc.first < fd.first) {
          b = d, d = c, fd = fc;
          c = b - kGolden * (b - a);
          fc = sigma_at(c);
        } else {
          a = c, c = d, fc = fd;
          d = a + kGolden * (b - a);
          fd = sigma_at(d);
        }
      }
      const auto best = fc.first < fd.first ? fc : fd;
      const double at = (fc.first < fd.first ? c : d) - h_prev;  // relative to the current state
      JointVector q_s;
      if (best.second.ok && best.first < options_.singular_tolerance && locate_singularity(x, best.second.q, q_s) &&
          (q_s - best.second.q).norm() < 1e-3 && at < event_h) {
        event_h = std::max(at, 0.0);
        event_step = best.second;
        event_step.q = q_s;
        stop = SelfMotionStop{StopReason::kSingularity, 0.0, -1, false, relative_smallest_singular(q_s)};
        if (at <= 0.0 && out.q.size() > 1) {  // the minimum lay in the previous step: drop its end
          out.psi.pop_back();
          out.q.pop_back();
          out.dq.pop_back();
          psi -= h_prev;
          event_h = at + h_prev;
        }
      }
    }
    const double d_new = wrapped_difference(s.q, q0, np).norm();
    farthest = std::max(farthest, d_new);
    if (farthest > 100.0 * options_.closure_tolerance && closure_g(q, dq) < 0.0 && closure_g(s.q, s.dq) >= 0.0 &&
        std::min(d_new, wrapped_difference(q, q0, np).norm()) < 2.0 * h + options_.closure_tolerance) {
      const auto [lo, hi] = locate(h, closure_g);
      const double at = 0.5 * (lo.first + hi.first);
      const Step mid = advance(x, q, dq, at, nullptr);
      if (mid.ok && wrapped_difference(mid.q, q0, np).norm() < options_.closure_tolerance && at < event_h) {
        event_h = at, event_step = mid;
        stop = SelfMotionStop{StopReason::kClosed, 0.0, -1, false, 0.0};
      }
    }
    if (std::isfinite(event_h)) {
      psi += event_h;
      stop.psi = psi;
      if (stop.reason == StopReason::kClosed) {
        // close exactly: the start again, shifted by whole turns of the joint angles
        JointVector shift = event_step.q - q0;
        for (int i = 0; i < shift.size(); ++i)
          shift[i] = i < np ? 2.0 * std::numbers::pi * std::round(shift[i] / (2.0 * std::numbers::pi)) : 0.0;
        out.shift = shift;
        event_step.q = q0 + shift;
        event_step.dq = out.dq.front();
      }
      if (stop.reason == StopReason::kSingularity) {  // the tangent is undefined there: arrive along the chord
        const JointVector chord = event_step.q - out.q.back();
        rikc::weighting_matrix(chain_, options_.criterion, event_step.q, W_);
        const double len = std::sqrt(chord.dot(W_ * chord));
        if (len > 0.0) event_step.dq = chord / len;
      }
      if (event_h > 0.0) {
        out.psi.push_back(psi);
        out.q.push_back(event_step.q);
        out.dq.push_back(event_step.dq);
      }
      out.stop = stop;
      break;
    }
    q_prev = q, dq_prev = dq, h_prev = h;
    sigma_prev = sigma, sigma = sigma_new;
    psi += h;
    q = s.q;
    dq = s.dq;
    test = s.test;
    out.psi.push_back(psi);
    out.q.push_back(q);
    out.dq.push_back(dq);
    h *= instant::DormandPrince<JointVector>::step_factor(en);
  }
  out.stop.psi = psi;
  return out;
}

namespace {
bool strictly_increasing(const std::vector<double>& psi) {
  return std::adjacent_find(psi.begin(), psi.end(), [](double a, double b) { return !(b > a); }) == psi.end();
}
}  // namespace

const char* to_string(TraceStatus status) {
  switch (status) {
    case TraceStatus::kTraced: return "traced";
    case TraceStatus::kStartOutsideLimits: return "start outside limits";
    case TraceStatus::kStartOffTask: return "start off task";
    case TraceStatus::kStartSingular: return "start singular";
    case TraceStatus::kTerminated: return "terminated";
    case TraceStatus::kDegenerate: return "degenerate";
  }
  return "?";
}

SelfMotionPath SelfMotionTracer::trace(const TaskVector& x, const JointVector& q0, const JointVector* direction,
                                       const TerminationCondition& stop) {
  TraceOutcome r = try_trace(x, q0, direction, stop);
  if (r.status != TraceStatus::kTraced) throw InvalidInput(r.message);
  return std::move(*r.path);
}

TraceOutcome SelfMotionTracer::try_trace(const TaskVector& x, const JointVector& q0, const JointVector* direction,
                                         const TerminationCondition& stop) {
  const int n = chain_.joint_coordinates(), np = chain_.kinematic_joints();
  if (q0.size() != n)
    throw InvalidInput("selfmotion: expected " + std::to_string(n) + " joint coordinates, got " + std::to_string(q0.size()));
  if (x.size() != space_.dim())
    throw InvalidInput("selfmotion: expected a task point of " + std::to_string(space_.dim()) + " coordinates");
  TraceOutcome out;
  auto failed = [&](TraceStatus status, std::string message) {
    out.status = status;
    out.message = std::move(message);
    return out;
  };
  for (int i = 0; i < n; ++i)
    if (q0[i] < chain_.lower_limit(i) || q0[i] > chain_.upper_limit(i))
      return failed(TraceStatus::kStartOutsideLimits, "selfmotion: the start's " + chain_.coordinate_name(i) + " = " +
                                                          std::to_string(q0[i]) + " is outside its limits [" +
                                                          std::to_string(chain_.lower_limit(i)) + ", " +
                                                          std::to_string(chain_.upper_limit(i)) + "]");
  JointVector q = q0;
  if (!correct(x, q)) return failed(TraceStatus::kStartOffTask, "selfmotion: the start does not converge onto the task point");
  if ((q - q0).norm() > 1e-6)
    return failed(TraceStatus::kStartOffTask, "selfmotion: the start is " + std::to_string((q - q0).norm()) +
                                                  " off the task point (project it first)");
  JointVector t0;
  if (!tangent(q, direction, t0)) return failed(TraceStatus::kStartSingular, "selfmotion: the start is singular (no unique tangent)");
  Half forward = trace_one(x, q, t0, stop, options_.max_arc_length);
  if (forward.psi.size() < 2 && forward.stop.reason == StopReason::kTerminated)
    return failed(TraceStatus::kTerminated, "selfmotion: terminated before the first step");
  if (forward.stop.reason == StopReason::kClosed || !options_.both_directions) {
    if (forward.psi.size() < 2) return failed(TraceStatus::kStartSingular, "selfmotion: no step from the start converges");
    if (!strictly_increasing(forward.psi))
      return failed(TraceStatus::kDegenerate, "selfmotion: the trace's arc lengths do not increase");
    SelfMotionStop start{StopReason::kMaxArcLength, 0.0, -1, false, 0.0};
    if (forward.stop.reason == StopReason::kClosed) start = SelfMotionStop{StopReason::kClosed, 0.0, -1, false, 0.0};
    out.path.emplace(std::move(forward.psi), std::move(forward.q), std::move(forward.dq), start, forward.stop, np,
                     forward.stop.reason == StopReason::kClosed, forward.shift);
    return out;
  }
  const JointVector back_dir = -t0;
  Half backward = trace_one(x, q, back_dir, stop, options_.max_arc_length);
  std::vector<double> psi;
  std::vector<JointVector> qs, dqs;
  for (size_t i = backward.psi.size(); i-- > 1;) {
    psi.push_back(-backward.psi[i]);
    qs.push_back(backward.q[i]);
    dqs.push_back(-backward.dq[i]);
  }
  for (size_t i = 0; i < forward.psi.size(); ++i) {
    psi.push_back(forward.psi[i]);
    qs.push_back(forward.q[i]);
    dqs.push_back(forward.dq[i]);
  }
  if (psi.size() < 2) return failed(TraceStatus::kStartSingular, "selfmotion: no step from the start converges");
  if (!strictly_increasing(psi)) return failed(TraceStatus::kDegenerate, "selfmotion: the trace's arc lengths do not increase");
  SelfMotionStop lower = backward.stop;
  lower.psi = -lower.psi;
  out.path.emplace(std::move(psi), std::move(qs), std::move(dqs), lower, forward.stop, np);
  return out;
}

TraceOutcome SelfMotionTracer::recentre(const TaskVector& x, const SelfMotionPath& path, double centre,
                                        const TerminationCondition& stop) {
  const int n = chain_.joint_coordinates(), np = chain_.kinematic_joints();
  if (x.size() != space_.dim())
    throw InvalidInput("selfmotion: expected a task point of " + std::to_string(space_.dim()) + " coordinates");
  if (path.configuration(0.0).size() != n)
    throw InvalidInput("selfmotion: expected a path of " + std::to_string(n) + " joint coordinates, got " +
                       std::to_string(path.configuration(0.0).size()));
  if (!std::isfinite(centre) || (!path.closed() && (centre < path.lower_bound() || centre > path.upper_bound())))
    throw InvalidInput("selfmotion: the centre psi = " + std::to_string(centre) + " lies outside the path's [" +
                       std::to_string(path.lower_bound()) + ", " + std::to_string(path.upper_bound()) + "]");
  auto afresh = [&] {
    const JointVector start = path.configuration(centre), direction = path.derivative(centre);
    return try_trace(x, start, &direction, stop);
  };
  // the open path of the kept and new samples, psi = 0 at the centre
  auto assemble = [&](std::vector<double> p, std::vector<JointVector> qs, std::vector<JointVector> dqs, SelfMotionStop lower,
                      SelfMotionStop upper) {
    for (double& v : p) v -= centre;
    lower.psi -= centre;
    upper.psi -= centre;
    TraceOutcome out;
    if (p.size() < 2 || !strictly_increasing(p)) return afresh();  // (a re-based arc length rounding onto its neighbour)
    out.path.emplace(std::move(p), std::move(qs), std::move(dqs), lower, upper, np);
    return out;
  };
  if (path.closed()) {  // the whole manifold already: the same samples, psi = 0 at the centre
    TraceOutcome out;
    out.path = path.rebased(centre);
    return out;
  }
  if (!options_.both_directions) return afresh();  // (a one-way trace's start is no stop to extend from)
  const std::vector<double> psi = path.arc_lengths();
  const std::vector<JointVector> q = path.configurations();
  const std::vector<JointVector> dq = path.tangents();

  // No kept sample nearer a cut or the centre than this (arc length; the steps are 1e-3 to 0.05): a
  // Hermite segment between two points each corrected onto the task (to eps = 1e-12) on its own is
  // off in its second derivative by about 6 eps / h^2, 0.06 at h = 1e-5.
  constexpr double kMinGap = 1e-5;
  const double w = options_.max_arc_length;
  const size_t last = psi.size() - 1;
  // an end that stopped at anything but the maximum arc length (a singular end's tangent is a chord)
  auto regular = [&](size_t j) {
    return (j != 0 || path.lower_stop().reason == StopReason::kMaxArcLength) &&
           (j != last || path.upper_stop().reason == StopReason::kMaxArcLength);
  };
  {  // the centre on a regular sample within kMinGap of it: the node moves that little along its path
    const size_t i = path.segment(centre);
    if (regular(i) && centre - psi[i] <= kMinGap) centre = psi[i];
    else if (i < last && regular(i + 1) && psi[i + 1] - centre <= kMinGap) centre = psi[i + 1];
  }
  const double lo = centre - w, hi = centre + w;
  std::vector<double> P;
  std::vector<JointVector> Q, D;
  SelfMotionStop lower = path.lower_stop(), upper = path.upper_stop();
  // the point at psi = c, one step from sample `from` (from `other` where `from` is not regular):
  // false when the step does not converge
  auto point_at = [&](double c, size_t from, size_t other) {
    if (!regular(from)) from = other;
    if (from > last || !regular(from)) return false;
    const double h = c - psi[from];
    if (h == 0.0) {
      P.push_back(c), Q.push_back(q[from]), D.push_back(dq[from]);
      return true;
    }
    const JointVector along = h >= 0.0 ? dq[from] : JointVector(-dq[from]);
    Step s = advance(x, q[from], along, std::abs(h), nullptr);
    if (!s.ok) return false;
    if (h < 0.0) s.dq = -s.dq;
    P.push_back(c), Q.push_back(s.q), D.push_back(s.dq);
    return true;
  };
  // the old samples kept, [first, end): inside the cuts by more than kMinGap; each cut point is a
  // step from the kept sample next to it
  const bool cut_lower = lo > psi.front() + kMinGap, cut_upper = hi < psi.back() - kMinGap;
  size_t first = 0, end = last + 1;
  if (cut_lower)
    while (first <= last && !(psi[first] > lo + kMinGap)) ++first;
  if (cut_upper) {
    end = first;
    while (end <= last && psi[end] < hi - kMinGap) ++end;
  }
  if (first >= end) return afresh();  // (a half width below the sample spacing)
  // an extension that stopped at a singularity in the old path's last step (its prior's): the old
  // samples past it would be kept, so the path is traced afresh
  auto extension_usable = [](const Half& ext) {
    return ext.stop.reason != StopReason::kClosed && !(ext.stop.reason == StopReason::kSingularity && ext.psi.size() < 2);
  };
  // the lower end
  if (cut_lower) {
    if (!point_at(lo, first, first - 1)) return afresh();
    lower = SelfMotionStop{StopReason::kMaxArcLength, lo, -1, false, 0.0};
  } else if (lo < psi.front() - kMinGap && lower.reason == StopReason::kMaxArcLength) {
    const Prior prior{q[1], -dq[1], psi[1] - psi[0]};
    const Half ext = trace_one(x, q[0], -dq[0], stop, psi.front() - lo, &prior);
    if (!extension_usable(ext)) return afresh();
    for (size_t j = ext.psi.size(); j-- > 1;) P.push_back(psi.front() - ext.psi[j]), Q.push_back(ext.q[j]), D.push_back(-ext.dq[j]);
    lower = ext.stop;
    lower.psi = psi.front() - ext.stop.psi;
  }
  // the kept samples, and one at the centre: a traced point, on the task as a fresh trace's start
  // is (the Hermite interpolant between samples is off it by up to h^4 |d^4q/dpsi^4| / 384)
  bool centred = false;
  for (size_t j = first; j < end; ++j) {
    if (!centred && psi[j] > centre) {
      centred = true;
      if (j == 0 || !point_at(centre, j - 1, j)) return afresh();
    }
    if (psi[j] == centre) centred = true;
    P.push_back(psi[j]), Q.push_back(q[j]), D.push_back(dq[j]);
  }
  if (!centred && !point_at(centre, end - 1, end)) return afresh();
  // the upper end
  if (cut_upper) {
    if (!point_at(hi, end - 1, end)) return afresh();
    upper = SelfMotionStop{StopReason::kMaxArcLength, hi, -1, false, 0.0};
  } else if (hi > psi.back() + kMinGap && upper.reason == StopReason::kMaxArcLength) {
    const Prior prior{q[last - 1], dq[last - 1], psi[last] - psi[last - 1]};
    const Half ext = trace_one(x, q[last], dq[last], stop, hi - psi.back(), &prior);
    if (!extension_usable(ext)) return afresh();
    for (size_t j = 1; j < ext.psi.size(); ++j) P.push_back(psi.back() + ext.psi[j]), Q.push_back(ext.q[j]), D.push_back(ext.dq[j]);
    upper = ext.stop;
    upper.psi = psi.back() + ext.stop.psi;
  }
  return assemble(std::move(P), std::move(Q), std::move(D), lower, upper);
}

}  // namespace bb::selfmotion
