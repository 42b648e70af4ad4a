// Hyfydy m2012fast muscle curves in closed form (Hyfydy user manual, muscle_force_m2012fast;
// model-spec §2.1). Pure functions of normalized quantities: l = l_f / l_opt, v = v_f / (l_opt ·
// v_max), ε = tendon strain. Each curve has its analytic derivative (tests check them against
// finite differences).
#pragma once

namespace exo::muscle {

/// Active force-length multiplier fL(l) = 1.5(l−1)^3 − 2.75(l−1)^2 + 1 for 0.46899 < l < 1.80528,
/// else 0 [-].
double active_force_length(double l);
/// d fL / d l [-].
double active_force_length_derivative(double l);

/// Force-velocity multiplier fV(v) [-]: 0 for v ≤ −1; 0.227(v+1)/(0.227−v) for −1 < v < 0;
/// (1.6v + 0.11)/(0.11 + v) for v ≥ 0 (shortening v < 0). fV(0) = 1, fV(+∞) → 1.6.
double force_velocity(double v);
/// d fV / d v [-].
double force_velocity_derivative(double v);
/// Inverse of fV on (0, 1.6): the normalized velocity v with fV(v) = f; −1 for f ≤ 0. Requires f
/// < 1.6.
double force_velocity_inverse(double f);

/// Passive fibre force-length fP(l) = 1.08027(l−1)^3 + 1.27368(l−1)^2 for l > 1, else 0 [-].
double passive_force_length(double l);
/// d fP / d l [-].
double passive_force_length_derivative(double l);

/// Tendon force-strain fT(ε) = 260.972 ε^2 + 7.9706 ε for ε > 0, else 0 [F/F_max]; fT(0.049)
/// ≈ 1.017.
double tendon_force_strain(double strain);
/// d fT / d ε [-].
double tendon_force_strain_derivative(double strain);

}  // namespace exo::muscle
