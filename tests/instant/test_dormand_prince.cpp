// The Dormand-Prince step (instant/dormand_prince.hpp): its order on a linear system with a known
// solution, and the first stage given by the caller (the self-motion tracer's tangent at the step's
// start, which it already has) giving the step it would have computed, to the bit.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

#include "instant/dormand_prince.hpp"

namespace bb::instant {
namespace {

using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 8, 1>;

// y' = A y with A a rotation generator plus damping: y(h) = exp(A h) y0 in closed form
Vector exact(const Vector& y0, double h) {
  const double d = std::exp(-0.3 * h), c = std::cos(2.0 * h), s = std::sin(2.0 * h);
  Vector y(2);
  y << d * (c * y0[0] - s * y0[1]), d * (s * y0[0] + c * y0[1]);
  return y;
}

bool rhs(double, const Vector& y, Vector& dy, double& rate) {
  dy.resize(2);
  dy << -0.3 * y[0] - 2.0 * y[1], 2.0 * y[0] - 0.3 * y[1];
  rate = y.squaredNorm();
  return true;
}

TEST(DormandPrince, ItsStepIsFifthOrder) {
  DormandPrince<Vector> dp;
  Vector y0(2), y, err;
  y0 << 1.0, 0.5;
  double integral = 0.0, previous = 0.0;
  for (const double h : {0.2, 0.1, 0.05}) {
    ASSERT_TRUE(dp.step(0.0, y0, h, rhs, y, err, integral));
    const double e = (y - exact(y0, h)).norm();
    // a local error of order h^6: halving h divides it by about 64 (at least 40 here)
    if (previous > 0.0) {
      EXPECT_GT(previous / e, 40.0) << "h = " << h;
    }
    previous = e;
    EXPECT_GT(err.norm(), e) << "the embedded estimate (order h^5) is the larger one";
  }
}

TEST(DormandPrince, AFirstStageGivenByTheCallerGivesTheSameStepToTheBit) {
  DormandPrince<Vector> dp;
  Vector y0(2), y_a, y_b, e_a, e_b, k0;
  y0 << 0.7, -1.3;
  double i_a = 0.0, i_b = 0.0, r0 = 0.0;
  ASSERT_TRUE(rhs(0.0, y0, k0, r0));
  int evaluations = 0;
  auto counted = [&](double t, const Vector& y, Vector& dy, double& rate) {
    ++evaluations;
    return rhs(t, y, dy, rate);
  };
  ASSERT_TRUE(dp.step(0.0, y0, 0.13, counted, y_a, e_a, i_a));
  EXPECT_EQ(evaluations, 7);
  evaluations = 0;
  ASSERT_TRUE(dp.step(0.0, y0, 0.13, counted, y_b, e_b, i_b, &k0, r0));
  EXPECT_EQ(evaluations, 6);
  EXPECT_TRUE(y_a == y_b);
  EXPECT_TRUE(e_a == e_b);
  EXPECT_EQ(i_a, i_b);
}

}  // namespace
}  // namespace bb::instant
