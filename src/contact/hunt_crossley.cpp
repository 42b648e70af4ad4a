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

}  // namespace exo::contact
