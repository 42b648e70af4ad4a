#include "muscle/activation.h"

#include <algorithm>

namespace exo::muscle {

double clamp_activation(const ActivationParams& p, double value) {
  return std::clamp(value, p.minimum_activation, 1.0);
}

double compute_activation_derivative(const ActivationParams& p, double excitation,
                                     double activation) {
  /* OpenSim3 MuscleFirstOrderActivationDynamicModel::calcDerivative (SCONE fork, division form for
   * τ_d). */
  const double u = clamp_activation(p, excitation);
  const double a = clamp_activation(p, activation);
  const double tau = u > a ? p.activation_time_constant * (0.5 + 1.5 * a)
                           : p.deactivation_time_constant / (0.5 + 1.5 * a);
  return (u - a) / tau;
}

}  // namespace exo::muscle
