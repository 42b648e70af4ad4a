#include "contact/hunt_crossley.h"

#include <gtest/gtest.h>

#include <cmath>

namespace exo::contact {
namespace {

constexpr double kRadius = 0.03;

SphereState at_height(double y, Vec3 v = {0, 0, 0}, Vec3 w = {0, 0, 0}) {
  SphereState s;
  s.center = {0.4, y, 0.08};
  s.velocity = v;
  s.angular_velocity = w;
  return s;
}

TEST(HuntCrossley, HertzCoefficient) {
  /* k = (4/3) √R E / 2^(3/2) = 408,248 N/m^1.5 for E = 5e6 Pa, R = 0.03 m (model-spec §1.5). */
  EXPECT_NEAR(hertz_coefficient(5e6, kRadius), 408248.29, 0.01);
  EXPECT_NEAR(hertz_coefficient(2e6, kRadius), 163299.32, 0.01);
}

TEST(HuntCrossley, StaticNormalForceIsKx15) {
  const HuntCrossleyParams p;
  for (double x : {1e-4, 1e-3, 5e-3}) {
    const ContactForce f = compute_sphere_plane_force(p, kRadius, at_height(kRadius - x));
    EXPECT_TRUE(f.in_contact);
    EXPECT_NEAR(f.penetration, x, 1e-15);
    EXPECT_NEAR(f.normal_force, 408248.29 * std::pow(x, 1.5), 1e-6 * f.normal_force);
    EXPECT_DOUBLE_EQ(f.force[1], f.normal_force);
    EXPECT_EQ(f.force[0], 0);
    EXPECT_EQ(f.force[2], 0);
    /* Applied halfway between the sphere's deepest point and the plane. */
    EXPECT_NEAR(f.point[1], -x / 2, 1e-15);
    EXPECT_EQ(f.point[0], 0.4);
    EXPECT_EQ(f.point[2], 0.08);
  }
  /* Touching or above: nothing. */
  EXPECT_FALSE(compute_sphere_plane_force(p, kRadius, at_height(kRadius)).in_contact);
  EXPECT_EQ(compute_sphere_plane_force(p, kRadius, at_height(0.2)).force[1], 0);
}

TEST(HuntCrossley, DampingOpposesNormalMotion) {
  const HuntCrossleyParams p;  // c = 1 s/m
  const double x = 2e-3, k = hertz_coefficient(p.stiffness, kRadius);
  const double elastic = k * std::pow(x, 1.5);
  /* Moving down (penetrating faster) at 0.2 m/s: f = k x^1.5 (1 + 1.5 c 0.2) > elastic. */
  const ContactForce down =
      compute_sphere_plane_force(p, kRadius, at_height(kRadius - x, {0, -0.2, 0}));
  EXPECT_NEAR(down.penetration_rate, 0.2, 1e-15);
  EXPECT_NEAR(down.normal_force, elastic * 1.3, 1e-9 * elastic);
  /* Moving up at 0.2 m/s: less than elastic. */
  const ContactForce up =
      compute_sphere_plane_force(p, kRadius, at_height(kRadius - x, {0, 0.2, 0}));
  EXPECT_NEAR(up.normal_force, elastic * 0.7, 1e-9 * elastic);
  /* Leaving faster than 1/(1.5 c): no pulling force. */
  const ContactForce fast =
      compute_sphere_plane_force(p, kRadius, at_height(kRadius - x, {0, 1.0, 0}));
  EXPECT_FALSE(fast.in_contact);
  EXPECT_EQ(fast.force[1], 0);
  /* The damping work over a symmetric in-out pass is dissipative: f(down) > f(up) at equal depth.
   */
  EXPECT_GT(down.normal_force, up.normal_force);
}

TEST(HuntCrossley, FrictionLaw) {
  HuntCrossleyParams p;
  EXPECT_EQ(friction_coefficient(p, 0), 0);
  /* At v_t: μ_d + (μ_s − μ_d) + μ_v v_t = μ_s + μ_v v_t (the peak of the Stribeck part). */
  EXPECT_NEAR(friction_coefficient(p, 0.15), 0.9 + 0.6 * 0.15, 1e-15);
  /* Far above v_t: → μ_d + μ_v v. */
  EXPECT_NEAR(friction_coefficient(p, 15.0), 0.6 + 2 * 0.3 / (1 + 1e4) + 0.6 * 15, 1e-12);
  /* Below v_t: linear ramp times the Stribeck term. */
  EXPECT_NEAR(friction_coefficient(p, 0.075), 0.5 * (0.6 + 2 * 0.3 / 1.25) + 0.6 * 0.075, 1e-15);

  const double x = 1e-3;
  /* Sliding forward and right: friction points back and left, magnitude f_n μ(|v|). */
  const ContactForce f =
      compute_sphere_plane_force(p, kRadius, at_height(kRadius - x, {0.3, 0, 0.4}));
  const double mu = friction_coefficient(p, 0.5);
  EXPECT_NEAR(f.friction_force, f.normal_force * mu, 1e-9);
  EXPECT_NEAR(f.force[0], -f.friction_force * 0.6, 1e-9);
  EXPECT_NEAR(f.force[2], -f.friction_force * 0.8, 1e-9);
  EXPECT_NEAR(f.force[1], f.normal_force, 1e-12);
}

TEST(HuntCrossley, RollingWithoutSlipHasNoFriction) {
  const HuntCrossleyParams p;
  const double x = 1e-3, vx = 0.5;
  /* Contact point sits r − x/2 below the centre; ω_z = −v_x / (r − x/2) makes its velocity zero. */
  const double wz = -vx / (kRadius - x / 2);
  const ContactForce f =
      compute_sphere_plane_force(p, kRadius, at_height(kRadius - x, {vx, 0, 0}, {0, 0, wz}));
  EXPECT_NEAR(f.point_velocity[0], 0, 1e-15);
  EXPECT_NEAR(f.friction_force, 0, 1e-9);
  /* Spinning the other way doubles the slip. */
  const ContactForce g =
      compute_sphere_plane_force(p, kRadius, at_height(kRadius - x, {vx, 0, 0}, {0, 0, -wz}));
  EXPECT_NEAR(g.point_velocity[0], 2 * vx, 1e-12);
  EXPECT_LT(g.force[0], 0);
}

TEST(HuntCrossley, FrictionSlopeMatchesFiniteDifferences) {
  const HuntCrossleyParams p;
  EXPECT_NEAR(friction_coefficient_slope(p, 0), (0.6 + 2 * 0.3) / 0.15 + 0.6, 1e-12);
  for (double v : {0.01, 0.1, 0.149, 0.151, 0.3, 2.0}) {
    const double e = 1e-7;
    const double fd = (friction_coefficient(p, v + e) - friction_coefficient(p, v - e)) / (2 * e);
    EXPECT_NEAR(friction_coefficient_slope(p, v), fd, 1e-6 * std::max(1.0, std::abs(fd))) << v;
  }
}

/* The analytic ∂force/∂velocity against central differences of the force law, in the stick
   region, while sliding in x and z, at zero slip, pressing in and lifting off. */
TEST(HuntCrossley, VelocityJacobianMatchesFiniteDifferences) {
  const HuntCrossleyParams p;
  const double x = 2e-3;
  const Vec3 velocities[] = {{0.05, 0, 0},     {0.5, 0.1, 0.3}, {0, -0.2, 0},
                             {-0.02, 0.05, 0}, {1.5, 0, -0.4},  {0.12, -0.3, 0.02}};
  for (const Vec3& v : velocities) {
    const SphereState s0 = at_height(kRadius - x, v, {0, 0, 0.7});
    const auto J = compute_sphere_plane_force_velocity_jacobian(
        p, kRadius, compute_sphere_plane_force(p, kRadius, s0));
    for (int c = 0; c < 3; ++c) {
      const double e = 1e-7;
      SphereState sp = s0, sm = s0;
      sp.velocity[c] += e;  // ω fixed: the contact point's velocity moves by the same amount
      sm.velocity[c] -= e;
      const ContactForce fp = compute_sphere_plane_force(p, kRadius, sp);
      const ContactForce fm = compute_sphere_plane_force(p, kRadius, sm);
      for (int r = 0; r < 3; ++r) {
        const double fd = (fp.force[r] - fm.force[r]) / (2 * e);
        EXPECT_NEAR(J[r][c], fd, 1e-5 * std::max(1.0, std::abs(fd)))
            << "row " << r << " col " << c << " v = " << v[0] << "," << v[1] << "," << v[2];
      }
    }
  }
  /* Stick region: the friction damping f_n μ'(0) dominates the normal damping 3/2 c f_h. */
  const SphereState still = at_height(kRadius - x, {0, 0, 0});
  const auto J = compute_sphere_plane_force_velocity_jacobian(
      p, kRadius, compute_sphere_plane_force(p, kRadius, still));
  const double fn = compute_sphere_plane_force(p, kRadius, still).normal_force;
  EXPECT_NEAR(J[0][0], -fn * friction_coefficient_slope(p, 0), 1e-9 * fn);
  EXPECT_NEAR(J[1][1], -1.5 * p.dissipation * fn, 1e-9 * fn);
  /* Out of contact: no force, no derivative. */
  const auto J0 = compute_sphere_plane_force_velocity_jacobian(
      p, kRadius,
      compute_sphere_plane_force(p, kRadius, at_height(kRadius + 1e-3, {0.3, -0.1, 0})));
  for (const auto& row : J0)
    for (double d : row) EXPECT_EQ(d, 0);
}

}  // namespace
}  // namespace exo::contact
