#include "muscle/hill.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "muscle/curves.h"

namespace exo::muscle {
namespace {

constexpr double kEquilibriumTol = 1e-6;  // the tolerance [F_max]

MuscleParams params(double fmax, double lopt, double lts, double penn) {
  MuscleParams p;
  p.max_isometric_force = fmax;
  p.optimal_fiber_length = lopt;
  p.tendon_slack_length = lts;
  p.pennation_angle = penn;
  return p;
}

/* The 7 H0914v3 right-leg muscles (model-spec §1.4). */
const std::vector<MuscleParams> kH0914 = {
    params(2594, 0.0976, 0.319, 0.2025), params(1944, 0.1569, 0.111, 0.3822),
    params(2186, 0.1066, 0.152, 0.2496), params(4530, 0.0993, 0.1231, 0.0785),
    params(2241, 0.051, 0.384, 0.1728),  params(3549, 0.044, 0.248, 0.4939),
    params(1579, 0.0683, 0.243, 0.1676)};

TEST(Hill, PennationGeometry) {
  const MuscleParams p = kH0914[5];  // soleus, α_opt = 0.4939
  EXPECT_NEAR(cos_pennation(p, p.optimal_fiber_length), std::cos(p.pennation_angle), 1e-15);
  EXPECT_NEAR(fiber_thickness(p), 0.044 * std::sin(0.4939), 1e-15);
  /* Constant thickness: l_f sin α = h for any fibre length. */
  for (double lf : {0.03, 0.05, 0.07}) {
    const double c = cos_pennation(p, lf);
    EXPECT_NEAR(lf * std::sqrt(1 - c * c), fiber_thickness(p), 1e-15);
  }
  /* The shortest fibre sits at the maximum pennation acos(0.1). */
  EXPECT_NEAR(cos_pennation(p, min_fiber_length(p)), 0.1, 1e-12);
  EXPECT_NEAR(cos_pennation(p, 0.5 * min_fiber_length(p)), 0.1, 1e-12);
}

TEST(Hill, VelocitySolveSatisfiesTheBalanceOnEveryBranch) {
  for (double a_fl : {0.0, 0.01, 0.3, 1.0}) {
    for (double beta : {0.1, 0.01}) {
      for (double y = -0.5; y < 2.5; y += 0.00731) {
        const double v = solve_normalized_fiber_velocity(a_fl, beta, y);
        EXPECT_NEAR(a_fl * force_velocity(v) + beta * v, y, 1e-12)
            << a_fl << " " << beta << " " << y;
      }
    }
  }
  /* Branch boundaries: y = a fL → v = 0; y = −β → v = −1. */
  EXPECT_NEAR(solve_normalized_fiber_velocity(0.7, 0.1, 0.7), 0.0, 1e-15);
  EXPECT_NEAR(solve_normalized_fiber_velocity(0.7, 0.1, -0.1), -1.0, 1e-12);
  /* Strictly increasing in y. */
  double prev = -1e9;
  for (double y = -0.5; y < 2.5; y += 0.01) {
    const double v = solve_normalized_fiber_velocity(0.5, 0.1, y);
    EXPECT_GT(v, prev);
    prev = v;
  }
}

TEST(Hill, OutputForceBalance) {
  for (const MuscleParams& p : kH0914) {
    for (double a : {0.01, 0.2, 1.0}) {
      for (double stretch : {0.98, 1.0, 1.02, 1.05}) {
        for (double lf_rel : {0.6, 0.9, 1.1, 1.4}) {
          const double lf = lf_rel * p.optimal_fiber_length;
          const double lmtu = stretch * p.tendon_slack_length + lf * cos_pennation(p, lf);
          const MuscleOutput o = compute_muscle_output(p, lmtu, 0.3, lf, a);
          const double along =
              (o.active_fiber_force + o.passive_fiber_force + o.damping_force) * o.cos_pennation;
          EXPECT_NEAR(o.tendon_force, along, 1e-9 * p.max_isometric_force);
          EXPECT_NEAR(o.tendon_length + o.fiber_length * o.cos_pennation, lmtu, 1e-15);
          EXPECT_NEAR(o.tendon_force, p.max_isometric_force * tendon_force_strain(stretch - 1),
                      1e-9);
          EXPECT_NEAR(
              o.fiber_velocity,
              o.normalized_fiber_velocity * p.optimal_fiber_length * p.max_contraction_velocity,
              1e-12 * (1 + std::abs(o.fiber_velocity)));
          EXPECT_NEAR(o.tendon_velocity, 0.3 - o.fiber_velocity / o.cos_pennation,
                      1e-12 * (1 + std::abs(o.tendon_velocity)));
          const MuscleSensors s = compute_sensors(p, o);
          EXPECT_DOUBLE_EQ(s.force, o.tendon_force / p.max_isometric_force);
          EXPECT_DOUBLE_EQ(s.length, lf_rel);
          EXPECT_DOUBLE_EQ(s.velocity, o.fiber_velocity / p.optimal_fiber_length);
        }
      }
    }
  }
  /* Tendon at 4.9 % strain ≈ 1.017 F_max. */
  const MuscleParams p = kH0914[3];
  const double lf = p.optimal_fiber_length;
  const MuscleOutput o =
      compute_muscle_output(p, 1.049 * p.tendon_slack_length + lf * cos_pennation(p, lf), 0, lf, 1);
  EXPECT_NEAR(o.tendon_force / p.max_isometric_force, 1.017, 1e-3);
  /* A slack tendon with an isometric, fully active fibre at l_opt: the fibre shortens. */
  const MuscleOutput slack = compute_muscle_output(p, 0.9 * p.tendon_slack_length + lf, 0, lf, 1);
  EXPECT_EQ(slack.tendon_force, 0);
  EXPECT_LT(slack.fiber_velocity, 0);
}

TEST(Hill, TendonVelocityMatchesFiniteDifference) {
  /* The kinematic identity v_t = v_mtu − v_f / cos α (constant thickness) against a finite
   * difference of the tendon length after one tiny explicit step of l_mtu and of the fibre-length
   * state. */
  const MuscleParams p = kH0914[0];
  double lmtu = 0.41, lf = compute_fiber_equilibrium(p, lmtu, 0.3).fiber_length;
  const double v_mtu = 0.2, h = 1e-6;
  const MuscleOutput o0 = compute_muscle_output(p, lmtu, v_mtu, lf, 0.3);
  const double lt0 = o0.tendon_length;
  lmtu += v_mtu * h;
  lf += o0.fiber_velocity * h;
  const MuscleOutput o1 = compute_muscle_output(p, lmtu, v_mtu, lf, 0.3);
  EXPECT_NEAR((o1.tendon_length - lt0) / h, o0.tendon_velocity, 1e-4);
}

TEST(Hill, EquilibriumResidualBelowTolerance) {
  for (const MuscleParams& p : kH0914) {
    for (double a : {0.01, 0.05, 0.3, 1.0}) {
      for (double rel : {0.95, 1.0, 1.1, 1.2, 1.3}) {
        /* MTU lengths around l_ts + l_opt cos α_opt. */
        const double lmtu =
            rel * (p.tendon_slack_length + p.optimal_fiber_length * std::cos(p.pennation_angle));
        const EquilibriumResult r = compute_fiber_equilibrium(p, lmtu, a);
        SCOPED_TRACE(std::to_string(p.max_isometric_force) + " a=" + std::to_string(a) +
                     " rel=" + std::to_string(rel));
        EXPECT_TRUE(r.converged);
        EXPECT_LT(std::abs(r.residual), kEquilibriumTol);
        /* At equilibrium the state derivative vanishes (up to the residual / damping). */
        const MuscleOutput o = compute_muscle_output(p, lmtu, 0, r.fiber_length, a);
        EXPECT_NEAR(o.tendon_force, r.tendon_force, 1e-9);
        EXPECT_LT(std::abs(o.normalized_fiber_velocity), 10 * kEquilibriumTol / p.fiber_damping);
      }
    }
  }
}

TEST(Hill, IntegratingTheFibreStateConvergesToEquilibrium) {
  const MuscleParams p = kH0914[3];  // vasti
  const double lmtu = 0.1231 + 0.0993 * std::cos(0.0785) + 0.01, a = 0.5;
  const EquilibriumResult eq = compute_fiber_equilibrium(p, lmtu, a);
  double lf = 1.15 * eq.fiber_length;
  for (int i = 0; i < 20000; ++i)
    lf += 1e-5 * compute_muscle_output(p, lmtu, 0, lf, a).fiber_velocity;
  EXPECT_NEAR(lf, eq.fiber_length, 1e-7);
}

}  // namespace
}  // namespace exo::muscle
