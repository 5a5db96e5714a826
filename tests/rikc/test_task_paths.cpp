// Task manipulation paths: analytic xdot against finite differences for every kind; the thesis's
// block-sliding and crank definitions; spline end conditions; positive definiteness checks.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <numbers>

#include "rikc/task_manipulation_path.hpp"
#include "rikc/thesis_models.hpp"

namespace bb::rikc {
namespace {

constexpr double kPi = std::numbers::pi;

// Central difference in t with h = 1e-6: the paths have |x'''| <= (2 pi)^3 * 0.2 ~ 50 (crank), so
// the truncation error is below 1e-11; rounding ~ 1e-16 * 10 / 1e-6 = 1e-9. Tolerance 1e-8.
void expect_derivative_matches(const TaskManipulationPath& task, const std::string& name) {
  for (double t : {0.0, 0.013, 0.25, 0.5, 0.77, 0.999, 1.0}) {
    TaskVector x, xdot, xp, xm;
    task.evaluate(t, x, &xdot);
    const double h = 1e-6;
    task.evaluate(t + h, xp);
    task.evaluate(t - h, xm);
    const TaskVector fd = (xp - xm) / (2 * h);
    EXPECT_LT((xdot - fd).cwiseAbs().maxCoeff(), 1e-8) << name << " at t = " << t;
  }
}

TaskManipulationPath spline_task(SplineEnd end, bool general) {
  Eigen::MatrixXd w(6, general ? 3 : 2);
  for (int i = 0; i < 6; ++i) {
    w(i, 0) = 0.5 + 0.2 * std::cos(i);
    w(i, 1) = 0.1 * std::sin(2.0 * i);
    if (general) w(i, 2) = 0.3 * i;
  }
  EigenCompliance::Profiles c;
  c.lambda1 = ScalarProfile::spline({0.01, 0.02, 0.015, 0.03}, end);
  c.lambda2 = ScalarProfile::linear(0.1, 0.2);
  c.angle = ScalarProfile::spline({0.0, 1.0, 0.5}, end);
  if (general) c.rotational = ScalarProfile::power(1.0, 0.5, 3.0);
  return TaskManipulationPath(TaskSpace{general ? TaskKind::kGeneralPlanar : TaskKind::kParticlePlanar, true},
                              std::make_shared<SplineMotion>(CubicSpline(w, end)),
                              std::make_shared<EigenCompliance>(c));
}

TEST(TaskPaths, AnalyticDerivativesMatchFiniteDifferences) {
  expect_derivative_matches(block_sliding_task(), "block sliding");
  expect_derivative_matches(crank_task(2.0), "crank gamma 2");
  expect_derivative_matches(crank_task(10.0), "crank gamma 10");
  expect_derivative_matches(five_r_task(TaskKind::kParticlePlanar), "5R particle");
  expect_derivative_matches(five_r_task(TaskKind::kGeneralPlanar), "5R general");
  expect_derivative_matches(spline_task(SplineEnd::kNotAKnot, false), "spline not-a-knot particle");
  expect_derivative_matches(spline_task(SplineEnd::kNatural, true), "spline natural general");
  TwistVector a(3), b(3);
  a << 0.5, 0, 0;
  b << 0.6, 0.1, 1;
  const TaskManipulationPath rigid(TaskSpace{TaskKind::kGeneralPlanar, false}, std::make_shared<LinearMotion>(a, b), nullptr);
  expect_derivative_matches(rigid, "rigid linear");
  const TaskManipulationPath circle(TaskSpace{TaskKind::kGeneralPlanar, false},
                                    std::make_shared<CircleMotion>(Vector2(0.4, 0.1), 0.2, 0.3, 2.0,
                                                                   std::make_shared<ScalarProfile>(ScalarProfile::linear(0, 1))),
                                    nullptr);
  expect_derivative_matches(circle, "rigid circle");
}

// A cycle started elsewhere (periodic ends, bb::global::boundary_task): the same points and
// velocities at the wrapped times, a smooth derivative across the old t = 1 = 0, and cycle_gap()
// tells a cycle (the crank, rounding only) from an open path.
TEST(TaskPaths, AShiftedCycleIsTheSameCycle) {
  const TaskManipulationPath crank = crank_task(2.0);
  EXPECT_LT(crank.cycle_gap(), 1e-12);
  EXPECT_GT(five_r_task(TaskKind::kParticlePlanar).cycle_gap(), 0.1);
  const double shift = 0.3;
  const TaskManipulationPath shifted = crank.shifted(shift);
  for (double tau : {0.0, 0.2, 0.69, 0.7, 0.71, 0.95, 1.0}) {
    TaskVector a, va, b, vb;
    shifted.evaluate(tau, a, &va);
    const double t = tau + shift > 1.0 ? tau + shift - 1.0 : tau + shift;
    crank.evaluate(t, b, &vb);
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-12) << tau;
    EXPECT_LT((va - vb).cwiseAbs().maxCoeff(), 1e-12) << tau;
  }
  expect_derivative_matches(shifted, "shifted crank");  // across tau = 0.7, the crank's t = 1 = 0
  EXPECT_THROW((void)crank.shifted(1.0), InvalidInput);
}

TEST(TaskPaths, BlockSlidingIsEquations2_37To2_40) {
  const auto task = block_sliding_task();
  for (double t : {0.0, 0.3, 1.0}) {
    TaskVector x;
    task.evaluate(t, x);
    const double gamma = 11 - std::pow(10, t);
    EXPECT_NEAR(x[0], 0.3 + 0.4 * t, 1e-15);
    EXPECT_NEAR(x[1], 0.15, 1e-15);
    EXPECT_NEAR(x[2], 0.1 / gamma, 1e-15);
    EXPECT_NEAR(x[3], 0.0, 1e-15);
    EXPECT_NEAR(x[4], 0.1, 1e-15);
  }
}

// (4.16)-(4.18) with docs/errata.md §11: the small compliance lambda2 / gamma is tangential, the large
// lambda2 = 0.1 radial.
TEST(TaskPaths, CrankCompliesRadiallyAndIsStiffTangentially) {
  const double gamma = 2.0;
  const auto task = crank_task(gamma);
  for (double t : {0.0, 0.1, 0.37, 0.8}) {
    TaskVector x;
    task.evaluate(t, x);
    EXPECT_NEAR(x[0], 0.5 + 0.2 * std::cos(2 * kPi * t), 1e-15);
    EXPECT_NEAR(x[1], 0.2 * std::sin(2 * kPi * t), 1e-15);
    const ComplianceMatrix c = task.compliance(t);
    const Eigen::Vector2d radial(std::cos(2 * kPi * t), std::sin(2 * kPi * t));
    const Eigen::Vector2d tangential(-std::sin(2 * kPi * t), std::cos(2 * kPi * t));
    EXPECT_NEAR(radial.dot(c * radial), 0.1, 1e-15);
    EXPECT_NEAR(tangential.dot(c * tangential), 0.1 / gamma, 1e-15);
    EXPECT_NEAR(radial.dot(c * tangential), 0.0, 1e-15);
  }
}

TEST(CubicSpline, NotAKnotReproducesACubicAndNaturalHasZeroEndCurvature) {
  Eigen::MatrixXd v(5, 1);
  auto cubic = [](double t) { return 1 - 2 * t + 3 * t * t - 4 * t * t * t; };
  for (int i = 0; i < 5; ++i) v(i, 0) = cubic(i / 4.0);
  const CubicSpline nak(v);
  for (double t : {0.05, 0.3, 0.61, 0.97}) {
    double y, dy;
    nak.evaluate(t, &y, &dy);
    EXPECT_NEAR(y, cubic(t), 1e-13);
    EXPECT_NEAR(dy, -2 + 6 * t - 12 * t * t, 1e-12);
  }
  const CubicSpline natural(v, SplineEnd::kNatural);
  const double h = 1e-4;
  for (double t : {0.0, 1.0 - 2 * h}) {  // one-sided second difference at each end
    double y0, y1, y2;
    natural.evaluate(t, &y0, nullptr);
    natural.evaluate(t + h, &y1, nullptr);
    natural.evaluate(t + 2 * h, &y2, nullptr);
    const double curvature = (y0 - 2 * y1 + y2) / (h * h);
    EXPECT_NEAR(curvature, 0.0, 0.05) << t;  // the difference sees s'' one step in: |s'''| h < 0.05
  }
  // three points, not-a-knot: the parabola through them (MATLAB's spline)
  Eigen::MatrixXd p(3, 1);
  p << 0.0, 1.0, 0.0;
  const CubicSpline parabola(p);
  double y;
  parabola.evaluate(0.25, &y, nullptr);
  EXPECT_NEAR(y, 4 * 0.25 * 0.75, 1e-14);
}

// Periodic ends: the spline through samples of a closed curve (cos 2 pi t, sin 4 pi t) closes with
// equal value, slope and curvature at t = 0 and t = 1, and converges to the curve at O(h^4).
TEST(CubicSpline, PeriodicClosesSmoothlyAndConvergesAtFourthOrder) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  auto curve = [&](double t) { return Eigen::Vector2d(std::cos(kTwoPi * t), std::sin(2.0 * kTwoPi * t)); };
  double previous_error = 0.0;
  for (int n : {17, 33}) {
    Eigen::MatrixXd v(n, 2);
    for (int i = 0; i < n; ++i) v.row(i) = curve(static_cast<double>(i) / (n - 1)).transpose();
    v.row(n - 1) = v.row(0);  // exactly closed, as the spline asks
    const CubicSpline s(v, SplineEnd::kPeriodic);
    double error = 0.0;
    for (int j = 0; j <= 1000; ++j) {
      const double t = j / 1000.0;
      Eigen::Vector2d y;
      s.evaluate(t, y.data(), nullptr);
      error = std::max(error, (y - curve(t)).cwiseAbs().maxCoeff());
    }
    // the seam: value and slope equal from both sides, and the curvature from both sides by the
    // one-sided formula (2 y0 - 5 y1 + 4 y2 - y3) / h^2, exact for the cubic piece on either side
    // (4 h is far inside a piece); rounding 12 eps |y| / h^2 < 3e-7 at h = 1e-4
    const double h = 1e-4;
    Eigen::Vector2d a[4], b[4], d0, d1;
    for (int j = 0; j < 4; ++j) {
      s.evaluate(j * h, a[j].data(), j == 0 ? d0.data() : nullptr);
      s.evaluate(1.0 - j * h, b[j].data(), j == 0 ? d1.data() : nullptr);
    }
    auto curvature = [&](const Eigen::Vector2d* y) { return Eigen::Vector2d((2 * y[0] - 5 * y[1] + 4 * y[2] - y[3]) / (h * h)); };
    EXPECT_LT((a[0] - b[0]).norm(), 1e-14);
    EXPECT_LT((d0 - d1).norm(), 1e-10) << n;
    EXPECT_LT((curvature(a) - curvature(b)).norm(), 1e-5) << n;
    EXPECT_GT(curvature(a).norm(), 1.0) << "the seam's curvature is not trivially zero";
    if (previous_error > 0.0) {
      EXPECT_GT(previous_error / error, 12.0) << "O(h^4): about 16 when h halves";
    }
    previous_error = error;
  }
  EXPECT_LT(previous_error, 2e-4);
  Eigen::MatrixXd open(4, 1);
  open << 0.0, 1.0, 0.5, 0.1;
  EXPECT_THROW(CubicSpline(open, SplineEnd::kPeriodic), InvalidInput);
  EXPECT_THROW(CubicSpline(Eigen::MatrixXd::Zero(2, 1), SplineEnd::kPeriodic), InvalidInput);
  Eigen::MatrixXd three(3, 1);  // three knots: the smallest closed spline
  three << 0.0, 1.0, 0.0;
  const CubicSpline loop(three, SplineEnd::kPeriodic);
  double y, dy0, dy1;
  loop.evaluate(0.0, &y, &dy0);
  loop.evaluate(1.0, &y, &dy1);
  EXPECT_NEAR(dy0, dy1, 1e-12);
}

TEST(TaskPaths, ValidateRejectsANonPositiveDefiniteCompliance) {
  EigenCompliance::Profiles c;
  c.lambda1 = ScalarProfile::linear(0.05, -0.05);  // crosses zero at t = 0.5
  c.lambda2 = ScalarProfile::constant(0.1);
  TwistVector a(2), b(2);
  a << 0.5, 0.0;
  b << 0.6, 0.0;
  const TaskManipulationPath task(TaskSpace{}, std::make_shared<LinearMotion>(a, b), std::make_shared<EigenCompliance>(c));
  try {
    task.validate();
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("t = 0.5"), std::string::npos) << e.what();
  }
}

TEST(TaskPaths, RejectsMismatchedDimensions) {
  TwistVector a(3), b(3);
  a << 0.5, 0.0, 0.0;
  b << 0.6, 0.0, 0.0;
  EXPECT_THROW(TaskManipulationPath(TaskSpace{TaskKind::kParticlePlanar, false}, std::make_shared<LinearMotion>(a, b), nullptr),
               InvalidInput);
  EXPECT_THROW(CubicSpline(Eigen::MatrixXd::Zero(1, 2)), InvalidInput);
}

}  // namespace
}  // namespace bb::rikc
