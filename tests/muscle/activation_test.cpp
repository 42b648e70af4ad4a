#include "muscle/activation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace exo::muscle {
namespace {

/* RK4 integration of ȧ = f(u, a) over `t` seconds with constant u. */
double integrate(const ActivationParams& p, double u, double a, double t, int steps) {
  const double h = t / steps;
  for (int i = 0; i < steps; ++i) {
    const double k1 = compute_activation_derivative(p, u, a);
    const double k2 = compute_activation_derivative(p, u, a + 0.5 * h * k1);
    const double k3 = compute_activation_derivative(p, u, a + 0.5 * h * k2);
    const double k4 = compute_activation_derivative(p, u, a + h * k3);
    a += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return a;
}

/* Closed-form time to go from a0 to a at constant u (separable ODE):
 * rising (u > a):  t = τ_a [(0.5 + 1.5u) ln((u − a0)/(u − a)) − 1.5 (a − a0)];
 * falling (u < a): t = τ_d/(0.5 + 1.5u) [ln((a0 − u)/(a − u)) + ln((0.5 + 1.5a)/(0.5 + 1.5a0))]. */
double rise_time(const ActivationParams& p, double u, double a0, double a) {
  return p.activation_time_constant *
         ((0.5 + 1.5 * u) * std::log((u - a0) / (u - a)) - 1.5 * (a - a0));
}
double fall_time(const ActivationParams& p, double u, double a0, double a) {
  return p.deactivation_time_constant / (0.5 + 1.5 * u) *
         (std::log((a0 - u) / (a - u)) + std::log((0.5 + 1.5 * a) / (0.5 + 1.5 * a0)));
}

TEST(Activation, Derivative) {
  const ActivationParams p;
  /* ȧ = (u − a)/(τ_a (0.5 + 1.5a)) when rising, (u − a)(0.5 + 1.5a)/τ_d when falling. */
  EXPECT_NEAR(compute_activation_derivative(p, 1.0, 0.2), 0.8 / (0.01 * 0.8), 1e-12);
  EXPECT_NEAR(compute_activation_derivative(p, 0.1, 0.6), -0.5 * 1.4 / 0.04, 1e-12);
  EXPECT_EQ(compute_activation_derivative(p, 0.3, 0.3), 0.0);
  /* Excitations below a_min are clamped: no decay below 0.01. */
  EXPECT_EQ(compute_activation_derivative(p, 0.0, 0.01), 0.0);
  EXPECT_NEAR(compute_activation_derivative(p, -5.0, 0.5),
              compute_activation_derivative(p, 0.01, 0.5), 1e-15);
  EXPECT_NEAR(compute_activation_derivative(p, 2.0, 0.5),
              compute_activation_derivative(p, 1.0, 0.5), 1e-15);
}

TEST(Activation, StepResponseMatchesClosedForm) {
  const ActivationParams p;
  for (double target : {0.3, 0.6, 0.9}) {
    const double u = 1.0, a0 = 0.01;
    const double t = rise_time(p, u, a0, target);
    EXPECT_NEAR(integrate(p, u, a0, t, 20000), target, 1e-9) << target;
  }
  for (double target : {0.8, 0.4, 0.1}) {
    const double u = 0.05, a0 = 1.0;
    const double t = fall_time(p, u, a0, target);
    EXPECT_NEAR(integrate(p, u, a0, t, 20000), target, 1e-9) << target;
  }
  /* Activation is about 4x faster than deactivation (10 vs 40 ms). */
  EXPECT_LT(rise_time(p, 1.0, 0.01, 0.5), fall_time(p, 0.01, 1.0, 0.5));
}

}  // namespace
}  // namespace exo::muscle
