#pragma once
// One embedded Runge-Kutta step, Dormand-Prince 5(4), with its error estimate: the integrator of
// every path the toolkit traces (joint paths in t, self-motion paths in arc length). Allocation
// free for the bounded Eigen types.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace bb::instant {

template <typename Vector>
class DormandPrince {
 public:
  static constexpr double kC[7] = {0.0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1.0, 1.0};
  static constexpr double kA[7][6] = {
      {0, 0, 0, 0, 0, 0},
      {1.0 / 5, 0, 0, 0, 0, 0},
      {3.0 / 40, 9.0 / 40, 0, 0, 0, 0},
      {44.0 / 45, -56.0 / 15, 32.0 / 9, 0, 0, 0},
      {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729, 0, 0},
      {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656, 0},
      {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
  static constexpr double kB[7] = {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84, 0};
  static constexpr double kE[7] = {35.0 / 384 - 5179.0 / 57600,    0, 500.0 / 1113 - 7571.0 / 16695,
                                   125.0 / 192 - 393.0 / 640,      -2187.0 / 6784 + 92097.0 / 339200,
                                   11.0 / 84 - 187.0 / 2100,       -1.0 / 40};

  /// The step from (s, y) of length h. f(s, y, dy, rate) evaluates the derivative dy and a scalar
  /// rate whose integral is accumulated into `integral` (the cost of a joint path); it returns false
  /// where the derivative does not exist, and then the step fails. On success y_new is the 5th-order
  /// solution and err the difference to the embedded 4th-order one. first: the derivative at (s, y)
  /// when the caller has it (with its rate first_rate): the first stage is then not evaluated.
  template <typename F>
  bool step(double s, const Vector& y, double h, F&& f, Vector& y_new, Vector& err, double& integral,
            const Vector* first = nullptr, double first_rate = 0.0) {
    double g[7];
    for (int i = 0; i < 7; ++i) {
      if (i == 0 && first) {
        k_[0] = *first;
        g[0] = first_rate;
        continue;
      }
      stage_ = y;
      for (int j = 0; j < i; ++j) stage_ += (h * kA[i][j]) * k_[j];
      if (!f(s + kC[i] * h, stage_, k_[i], g[i])) return false;
    }
    y_new = y;
    err.setZero(y.size());
    integral = 0.0;
    for (int i = 0; i < 7; ++i) {
      y_new += (h * kB[i]) * k_[i];
      err += (h * kE[i]) * k_[i];
      integral += h * kB[i] * g[i];
    }
    return true;
  }

  /// Scaled error norm: max_i |err_i| / (atol + rtol max(|y_i|, |y_new_i|)); <= 1 accepts the step.
  static double error_norm(const Vector& y, const Vector& y_new, const Vector& err, double rtol, double atol) {
    double e = 0.0;
    for (Eigen::Index i = 0; i < y.size(); ++i)
      e = std::max(e, std::abs(err[i]) / (atol + rtol * std::max(std::abs(y[i]), std::abs(y_new[i]))));
    return e;
  }

  /// The step-size controller of DOPRI5 (Hairer, Norsett & Wanner, Solving Ordinary Differential
  /// Equations I, Sec. II.4 and its code): proportional-integral, (err)^-(0.2 - 0.75 beta) times
  /// (err of the last accepted step)^beta with beta = 0.04, so that a step size held by stability (a
  /// stiff term, such as the bi-directional planner's steering near the middle time) settles instead
  /// of growing into a rejection every other step; no growth in the step after a rejection.
  class Controller {
   public:
    /// The factor on h after an accepted step with this error norm (<= 1).
    double accepted(double err_norm) {
      const double err = std::max(err_norm, 1e-300);
      double f = 0.9 * std::pow(err, -kExponent) * std::pow(previous_, kBeta);
      f = std::clamp(f, 0.2, after_rejection_ ? 1.0 : 10.0);
      previous_ = std::max(err, 1e-4);
      after_rejection_ = false;
      return std::isfinite(f) ? f : 1.0;
    }
    /// The factor on h after a rejected step (error norm > 1, or not finite).
    double rejected(double err_norm) {
      after_rejection_ = true;
      if (!std::isfinite(err_norm)) return 0.2;
      return std::clamp(0.9 * std::pow(err_norm, -kExponent), 0.2, 1.0);
    }

   private:
    static constexpr double kBeta = 0.04, kExponent = 0.2 - 0.75 * kBeta;
    double previous_ = 1e-4;
    bool after_rejection_ = false;
  };

  /// The usual step-size factor for an error norm, clamped to [0.2, 5].
  static double step_factor(double err_norm) {
    if (!std::isfinite(err_norm)) return 0.2;
    if (err_norm <= 0.0) return 5.0;
    return std::clamp(0.9 * std::pow(err_norm, -0.2), 0.2, 5.0);
  }

 private:
  Vector stage_, k_[7];
};

}  // namespace bb::instant
