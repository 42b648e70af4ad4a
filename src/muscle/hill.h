// Hill-type muscle-tendon unit with elastic tendon, constant-thickness pennation and fibre damping
// (Hyfydy muscle_force_m2012fast, Millard et al. 2013 damped equilibrium model; model-spec §2.1).
// The fibre length l_f is a continuous state; its derivative (the fibre velocity) follows in closed
// form from the force balance  F_T(l_t) = F_max (a fL(l) fV(v) + fP(l) + β v) cos α  (monotone in v
// because β > 0). Pure functions, no Simbody; the sim module maps model::Muscle → MuscleParams.
#pragma once

namespace exo::muscle {

/// The parameters of one muscle-tendon unit (SI).
struct MuscleParams {
  double max_isometric_force = 0;        ///< F_max [N].
  double optimal_fiber_length = 0;       ///< l_opt [m].
  double tendon_slack_length = 0;        ///< l_ts [m].
  double pennation_angle = 0;            ///< α_opt, pennation at l_opt [rad].
  double max_contraction_velocity = 10;  ///< v_max [l_opt/s].
  double fiber_damping = 0.1;            ///< β [-] (Hyfydy xi).
};

/// Largest pennation angle [rad]: acos(0.1) (OpenSim3 Millard2012 default maximum_pennation_angle).
inline constexpr double kMaxPennationAngle = 1.4706289056333368;

/// Constant fibre thickness h = l_opt sin α_opt [m] (constant-thickness pennation model).
double fiber_thickness(const MuscleParams& p);
/// Smallest admissible fibre length [m]: max(h / sin(kMaxPennationAngle), 0.01 l_opt).
double min_fiber_length(const MuscleParams& p);
/// Pennation at fibre length l_f: cos α = sqrt(1 − (h/l_f)^2) [-]; l_f is clamped to
/// min_fiber_length.
double cos_pennation(const MuscleParams& p, double fiber_length);

/// Everything a muscle produces at one instant (for forces, sensors, metabolics and outputs).
struct MuscleOutput {
  double fiber_length = 0;               ///< l_f used (clamped to min_fiber_length) [m].
  double fiber_velocity = 0;             ///< v_f = dl_f/dt [m/s] (negative = shortening).
  double normalized_fiber_velocity = 0;  ///< v = v_f / (l_opt v_max) [-].
  double cos_pennation = 1;              ///< cos α [-].
  double tendon_length = 0;              ///< l_t = l_mtu − l_f cos α [m].
  double tendon_strain = 0;              ///< (l_t − l_ts)/l_ts [-].
  double tendon_velocity = 0;            ///< v_mtu − v_f / cos α [m/s].
  double tendon_force = 0;               ///< F_T [N] (applied along the path).
  double active_fiber_force = 0;         ///< F_max a fL fV along the fibre [N] (Wang2012 F_act).
  double passive_fiber_force = 0;        ///< F_max fP along the fibre [N].
  double damping_force = 0;              ///< F_max β v along the fibre [N].
  double active_force_length = 0;        ///< fL(l) [-].
  double force_velocity = 0;             ///< fV(v) [-].
};

/// The muscle state derivative and outputs for MTU length l_mtu [m], MTU lengthening speed v_mtu
/// [m/s], fibre length state l_f [m] and activation a [-]: solves the force balance for v_f in
/// closed form. When l_f is at or below min_fiber_length the fibre velocity is not allowed to be
/// negative.
MuscleOutput compute_muscle_output(const MuscleParams& p, double mtu_length, double mtu_velocity,
                                   double fiber_length, double activation);

/// The normalized fibre velocity v solving  a_fl · fV(v) + β v = y  (a_fl = a·fL ≥ 0, β > 0)
/// exactly (piecewise quadratic; unique because the left side is strictly increasing in v).
double solve_normalized_fiber_velocity(double a_fl, double beta, double y);

/// Result of the static fibre equilibrium.
struct EquilibriumResult {
  double fiber_length = 0;  ///< l_f [m].
  double tendon_force = 0;  ///< F_T [N] at that l_f.
  double residual = 0;      ///< (F_T − F_fibre cos α) / F_max at v_f = 0 [-].
  int iterations = 0;       ///<
  bool converged = false;   ///< |residual| ≤ tolerance.
};

/// Options of compute_fiber_equilibrium.
struct EquilibriumOptions {
  double tolerance = 1e-9;   ///< on |residual| [F_max] (well below the 1e-6 the issue requires).
  int max_iterations = 100;  ///<
};

/// Fibre length with tendon force = fibre force along the tendon at activation a and zero fibre
/// velocity (SCONE zero_velocity_equilibration; fibre damping term vanishes). Safeguarded Newton on
/// a bracket [min_fiber_length, slack length]. When the MTU is shorter than l_ts + minimal fibre
/// (tendon slack for all l_f), returns the fibre at min(l_mtu-determined slack length, the
/// passive-free length) with converged reflecting the residual.
EquilibriumResult compute_fiber_equilibrium(const MuscleParams& p, double mtu_length,
                                            double activation,
                                            const EquilibriumOptions& options = {});

/// Reflex sensor signals (SCONE MuscleOpenSim3; model-spec §2.3).
struct MuscleSensors {
  double force = 0;     ///< F = F_T / F_max [-].
  double length = 0;    ///< L = l_f / l_opt [-].
  double velocity = 0;  ///< V = v_f / l_opt [1/s] (NOT divided by v_max).
};

/// Sensor values from a MuscleOutput.
MuscleSensors compute_sensors(const MuscleParams& p, const MuscleOutput& out);

}  // namespace exo::muscle
