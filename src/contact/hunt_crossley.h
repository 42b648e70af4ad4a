// Hunt-Crossley sphere vs ground-plane contact, the same law as Simbody's HuntCrossleyForce (used
// by OpenSim's HuntCrossleyForce in H0914v3.osim; model-spec §1.5), as a pure kernel without
// Simbody.
//
// Ground: the half-space y ≤ 0, normal n = +y. Both surfaces have the same material, so with
// Simbody's combination rules (stored stiffness E^(2/3), s = 1/2, E_eff = (E^(2/3)/2)^(3/2) = E /
// 2^(3/2), c = c1 s + c2 (1−s) = c) the normal force is
//   f_n = k x^(3/2) (1 + 3/2 c ẋ),   k = (4/3) √R E_eff = (4/3) √R E / 2^(3/2),
// x = penetration = r − y_centre, ẋ = −(velocity of the contact point)·n, R = sphere radius.
// For E = 5e6 Pa, R = 0.03 m: k = 408,248 N/m^1.5. f_n is clamped at 0 (no pull when separating
// fast). Friction (Hollars, Simbody): f_t = f_n [min(v_s/v_t, 1)(μ_d + 2(μ_s − μ_d)/(1 +
// (v_s/v_t)^2)) + μ_v v_s], opposing the slip velocity v_s of the sphere's material point at the
// contact point. The force acts at the contact point halfway between the sphere's deepest point and
// the plane (Simbody ContactTracker::HalfSpaceSphere origin, shifted by depth (1/2 − s) = 0 for
// equal materials).
#pragma once

#include <array>

namespace exo::contact {

/// A 3-vector in ground (x forward, y up, z right).
using Vec3 = std::array<double, 3>;

/// Material of plane and sphere (one OpenSim ContactParameters entry for both; model-spec §1.5).
struct HuntCrossleyParams {
  double stiffness = 5e6;             ///< E [Pa] as given to OpenSim/Simbody (H0914v3: 5e6).
  double dissipation = 1;             ///< c [s/m].
  double static_friction = 0.9;       ///< μ_s [-].
  double dynamic_friction = 0.6;      ///< μ_d [-].
  double viscous_friction = 0.6;      ///< μ_v [s/m].
  double transition_velocity = 0.15;  ///< v_t [m/s].
};

/// The Hertz coefficient k [N/m^1.5] of a sphere of radius R [m] on a plane, both of stiffness E
/// [Pa]: (4/3) √R E / 2^(3/2).
double hertz_coefficient(double stiffness, double radius);

/// The kinematics of one sphere: its centre and the rigid motion of the body that carries it.
struct SphereState {
  Vec3 center{};            ///< sphere centre in ground [m].
  Vec3 velocity{};          ///< velocity of the body point at the centre [m/s].
  Vec3 angular_velocity{};  ///< body angular velocity in ground [rad/s] (planar: (0, 0, ω)).
};

/// The contact force on a sphere.
struct ContactForce {
  bool in_contact = false;      ///< penetration > 0 and f_n > 0.
  double penetration = 0;       ///< x [m] (≤ 0 reported as 0).
  double penetration_rate = 0;  ///< ẋ [m/s].
  double normal_force = 0;      ///< f_n [N] ≥ 0.
  double friction_force = 0;    ///< |f_t| [N].
  Vec3 force{};  ///< total force on the sphere's body, in ground [N] (ground gets −force).
  Vec3 point{};  ///< application point in ground [m]: (x_c, −x/2, z_c).
  Vec3 point_velocity{};  ///< velocity of the sphere body's material point there [m/s].
};

/// Hunt-Crossley force of the ground plane y = 0 on a sphere of radius `radius` [m].
ContactForce compute_sphere_plane_force(const HuntCrossleyParams& p, double radius,
                                        const SphereState& s);

/// The friction coefficient (Hollars / Simbody) for slip speed v_s ≥ 0 [m/s]:
/// min(v_s/v_t, 1)(μ_d + 2(μ_s − μ_d)/(1 + (v_s/v_t)^2)) + μ_v v_s [-].
double friction_coefficient(const HuntCrossleyParams& p, double slip_speed);

/// dμ/dv_s of friction_coefficient [s/m] (at v_s = 0: (μ_d + 2(μ_s − μ_d))/v_t + μ_v, the slope
/// of the regularised stick region).
double friction_coefficient_slope(const HuntCrossleyParams& p, double slip_speed);

/// ∂force/∂point_velocity of compute_sphere_plane_force [N·s/m] at the force `f` it returned for a
/// sphere of radius `radius`, row = force component, column = velocity component (ground axes), at
/// fixed position: the damping of the normal law (f_n through ẋ) and of friction. All zero out of
/// contact. The semi-implicit integrator (src/sim) takes this
/// damping implicitly: on a light foot the friction slope f_n·μ'(0) ≈ 8.6 f_n [N·s/m] is the
/// stiffest term of the walking model.
std::array<Vec3, 3> compute_sphere_plane_force_velocity_jacobian(const HuntCrossleyParams& p,
                                                                 double radius,
                                                                 const ContactForce& f);

}  // namespace exo::contact
