#include "contact/hunt_crossley.h"

#include <algorithm>
#include <cmath>

namespace exo::contact {

double hertz_coefficient(double stiffness, double radius) {
  /* Simbody stores E^(2/3) per surface; equal surfaces: s = 1/2, k_s = E^(2/3)/2, f = (4/3)
   * k_s^(3/2) √R x^(3/2). */
  const double ks = 0.5 * std::cbrt(stiffness * stiffness);
  return 4.0 / 3.0 * ks * std::sqrt(ks) * std::sqrt(radius);
}

double friction_coefficient(const HuntCrossleyParams& p, double slip_speed) {
  const double vrel = slip_speed / p.transition_velocity;
  return std::min(vrel, 1.0) * (p.dynamic_friction +
                                2 * (p.static_friction - p.dynamic_friction) / (1 + vrel * vrel)) +
         p.viscous_friction * slip_speed;
}

double friction_coefficient_slope(const HuntCrossleyParams& p, double slip_speed) {
  const double vt = p.transition_velocity;
  const double r = slip_speed / vt, dmu = p.static_friction - p.dynamic_friction;
  const double q = 1 + r * r;
  if (r < 1)  // d/dv [r (μ_d + 2Δ/q)] = (1/v_t)(μ_d + 2Δ/q − 4Δ r²/q²)
    return (p.dynamic_friction + 2 * dmu / q - 4 * dmu * r * r / (q * q)) / vt + p.viscous_friction;
  return -4 * dmu * r / (vt * q * q) + p.viscous_friction;
}

ContactForce compute_sphere_plane_force(const HuntCrossleyParams& p, double radius,
                                        const SphereState& s) {
  ContactForce f;
  const double depth = radius - s.center[1];
  if (depth <= 0) return f;
  f.penetration = depth;
  /* Contact point halfway between the sphere's deepest point (y = −x) and the plane (y = 0). */
  f.point = {s.center[0], -0.5 * depth, s.center[2]};
  /* Velocity of the sphere body's material point at the contact point: v + ω × (point − centre). */
  const double rx = f.point[0] - s.center[0], ry = f.point[1] - s.center[1],
               rz = f.point[2] - s.center[2];
  const Vec3& w = s.angular_velocity;
  f.point_velocity = {s.velocity[0] + w[1] * rz - w[2] * ry, s.velocity[1] + w[2] * rx - w[0] * rz,
                      s.velocity[2] + w[0] * ry - w[1] * rx};
  f.penetration_rate = -f.point_velocity[1];
  const double fh = hertz_coefficient(p.stiffness, radius) * depth * std::sqrt(depth);
  const double fn = fh * (1 + 1.5 * p.dissipation * f.penetration_rate);
  if (fn <= 0) return f;
  f.in_contact = true;
  f.normal_force = fn;
  f.force = {0, fn, 0};
  const double vx = f.point_velocity[0], vz = f.point_velocity[2];
  const double slip = std::sqrt(vx * vx + vz * vz);
  if (slip > 0) {
    f.friction_force = fn * friction_coefficient(p, slip);
    f.force[0] = -f.friction_force * vx / slip;
    f.force[2] = -f.friction_force * vz / slip;
  }
  return f;
}

std::array<Vec3, 3> compute_sphere_plane_force_velocity_jacobian(const HuntCrossleyParams& p,
                                                                 double radius,
                                                                 const ContactForce& f) {
  std::array<Vec3, 3> J{};
  if (!f.in_contact) return J;
  /* f_n = f_h (1 − 3/2 c v_y) with ẋ = −v_y: ∂f_n/∂v_y = −3/2 c f_h. */
  const double depth = f.penetration;
  const double fh = hertz_coefficient(p.stiffness, radius) * depth * std::sqrt(depth);
  const double dfn_dvy = -1.5 * p.dissipation * fh;
  J[1][1] = dfn_dvy;
  /* f_t = −f_n g(v_t), g = μ(|v_t|) v_t/|v_t| on the tangential slip (x, z):
     ∂g/∂v_t = μ' t̂t̂ᵀ + (μ/s)(I − t̂t̂ᵀ), → μ'(0) I as s → 0; ∂f_t/∂v_y = −g ∂f_n/∂v_y. */
  const double vx = f.point_velocity[0], vz = f.point_velocity[2];
  const double slip = std::sqrt(vx * vx + vz * vz);
  const double slope = friction_coefficient_slope(p, slip);
  double gx = 0, gz = 0, tx = 1, tz = 0, secant = slope;
  if (slip > 1e-12) {
    const double mu = friction_coefficient(p, slip);
    tx = vx / slip;
    tz = vz / slip;
    gx = mu * tx;
    gz = mu * tz;
    secant = mu / slip;
  }
  const double fn = f.normal_force;
  const int t[2] = {0, 2};
  const double th[2] = {tx, tz};
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      J[t[a]][t[b]] =
          -fn * (slope * th[a] * th[b] + secant * ((a == b ? 1.0 : 0.0) - th[a] * th[b]));
  J[0][1] = -gx * dfn_dvy;
  J[2][1] = -gz * dfn_dvy;
  return J;
}

}  // namespace exo::contact
