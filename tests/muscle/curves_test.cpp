#include "muscle/curves.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace exo::muscle {
namespace {

constexpr double kFdStep = 1e-6;
constexpr double kFdTol = 1e-6;

double central_difference(const std::function<double(double)>& f, double x) {
  return (f(x + kFdStep) - f(x - kFdStep)) / (2 * kFdStep);
}

TEST(Curves, ClosedFormValues) {
  EXPECT_DOUBLE_EQ(active_force_length(1.0), 1.0);
  EXPECT_DOUBLE_EQ(force_velocity(0.0), 1.0);
  EXPECT_DOUBLE_EQ(passive_force_length(1.0), 0.0);
  EXPECT_NEAR(tendon_force_strain(0.049), 1.017, 1e-3);
  EXPECT_NEAR(tendon_force_strain(0.049), 260.972 * 0.049 * 0.049 + 7.9706 * 0.049, 1e-15);
  EXPECT_EQ(tendon_force_strain(-0.01), 0.0);
  /* fP(1.7) ≈ 1 (OpenSim's "strain 0.7 at one normalized force"), model-spec §2.1. */
  EXPECT_NEAR(passive_force_length(1.7), 0.995, 1e-3);
  EXPECT_EQ(passive_force_length(0.9), 0.0);
  /* fL support ends and shape. */
  EXPECT_EQ(active_force_length(0.46), 0.0);
  EXPECT_EQ(active_force_length(1.81), 0.0);
  EXPECT_NEAR(active_force_length(0.46899), 0.0, 1e-4);
  EXPECT_NEAR(active_force_length(1.80528), 0.0, 1e-4);
  EXPECT_NEAR(active_force_length(0.5), 1.5 * -0.125 - 2.75 * 0.25 + 1, 1e-15);
  for (double l = 0.5; l < 1.8; l += 0.01) EXPECT_LE(active_force_length(l), 1.0);
  /* fV limits: zero at −v_max, asymptote 1.6. */
  EXPECT_EQ(force_velocity(-1.0), 0.0);
  EXPECT_EQ(force_velocity(-2.0), 0.0);
  EXPECT_NEAR(force_velocity(-1.0 + 1e-12), 0.0, 1e-10);
  EXPECT_NEAR(force_velocity(1e6), 1.6, 1e-6);
  EXPECT_NEAR(force_velocity(-0.5), 0.227 * 0.5 / 0.727, 1e-15);
  EXPECT_NEAR(force_velocity(0.5), (0.8 + 0.11) / 0.61, 1e-15);
}

TEST(Curves, ForceVelocityIsMonotoneAndContinuous) {
  double prev = -1;
  for (double v = -0.999; v < 3; v += 0.001) {
    const double f = force_velocity(v);
    EXPECT_GT(f, prev) << v;
    prev = f;
  }
  EXPECT_NEAR(force_velocity(-1e-12), force_velocity(1e-12), 1e-10);
}

TEST(Curves, InverseForceVelocity) {
  for (double v = -0.999; v < 20; v += 0.0137) {
    EXPECT_NEAR(force_velocity_inverse(force_velocity(v)), v, 1e-9 * (1 + std::abs(v))) << v;
  }
  for (double f = 0.001; f < 1.599; f += 0.0011) {
    EXPECT_NEAR(force_velocity(force_velocity_inverse(f)), f, 1e-12) << f;
  }
  EXPECT_EQ(force_velocity_inverse(0.0), -1.0);
  EXPECT_EQ(force_velocity_inverse(1.0), 0.0);
}

TEST(Curves, DerivativesMatchFiniteDifferences) {
  for (double l = 0.3; l < 2.0; l += 0.0123) {
    if (std::abs(l - 0.46899) < 1e-4 || std::abs(l - 1.80528) < 1e-4) continue;  // support ends
    EXPECT_NEAR(active_force_length_derivative(l), central_difference(active_force_length, l),
                kFdTol)
        << l;
    EXPECT_NEAR(passive_force_length_derivative(l), central_difference(passive_force_length, l),
                kFdTol)
        << l;
  }
  for (double v = -1.5; v < 3; v += 0.0123) {
    if (std::abs(v) < 1e-4 || std::abs(v + 1) < 1e-4) continue;  // kinks at 0 and −1
    EXPECT_NEAR(force_velocity_derivative(v), central_difference(force_velocity, v), kFdTol * 10)
        << v;
  }
  for (double e = -0.02; e < 0.1; e += 0.00123) {
    if (std::abs(e) < 1e-4) continue;
    EXPECT_NEAR(tendon_force_strain_derivative(e), central_difference(tendon_force_strain, e), 1e-5)
        << e;
  }
}

}  // namespace
}  // namespace exo::muscle
