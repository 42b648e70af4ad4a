// OpenSim3 (SCONE fork) first-order activation dynamics, MuscleFirstOrderActivationDynamicModel
// (model-spec §2.2): u and a clamped to [a_min, 1]; τ = τ_a(0.5 + 1.5a) if u > a else τ_d / (0.5
// + 1.5a); ȧ = (u − a) / τ.
#pragma once

namespace exo::muscle {

/// Activation-dynamics constants.
struct ActivationParams {
  double activation_time_constant = 0.01;    ///< τ_a [s].
  double deactivation_time_constant = 0.04;  ///< τ_d [s].
  double minimum_activation = 0.01;          ///< a_min [-]; u and a are clamped to [a_min, 1].
};

/// da/dt [1/s] for excitation u and activation a (both clamped to [a_min, 1] first).
double compute_activation_derivative(const ActivationParams& p, double excitation,
                                     double activation);

/// Clamps an excitation or activation to [a_min, 1].
double clamp_activation(const ActivationParams& p, double value);

}  // namespace exo::muscle
