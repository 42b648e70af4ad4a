#include "muscle/metabolics.h"

#include <algorithm>
#include <cmath>

namespace exo::muscle {
namespace {
constexpr double kHalfPi = 1.5707963267948966;
}

double muscle_mass(const MetabolicParams& p, double max_isometric_force,
                   double optimal_fiber_length) {
  return max_isometric_force / p.specific_tension * p.muscle_density * optimal_fiber_length;
}

double wang2012_basal_power(double model_mass) { return 1.51 * model_mass; }
double uchida2016_basal_power(double model_mass) { return 1.2 * model_mass; }

double compute_wang2012_power(const MetabolicParams& p, const MetabolicInput& in) {
  /* SCONE EffortMeasure::GetWang2012, one muscle (the basal term is added once per model). */
  const double mass = muscle_mass(p, in.max_isometric_force, in.optimal_fiber_length);
  const double r = p.slow_twitch_ratio;
  const double fa = 40 * r * std::sin(kHalfPi * in.excitation) +
                    133 * (1 - r) * (1 - std::cos(kHalfPi * in.excitation));
  const double fm = 74 * r * std::sin(kHalfPi * in.activation) +
                    111 * (1 - r) * (1 - std::cos(kHalfPi * in.activation));
  const double l = in.fiber_length / in.optimal_fiber_length;
  double g = 0;
  if (l < 0.5) {
    g = 0.5;
  } else if (l < 1.0) {
    g = l;
  } else if (l < 1.5) {
    g = -2 * l + 3;
  }
  const double v = in.fiber_velocity;
  return mass * fa + mass * g * fm + std::max(0.0, 0.25 * in.force * -v) +
         std::max(0.0, in.active_fiber_force * -v);
}

double compute_uchida2016_power(const MetabolicParams& p, const MetabolicInput& in) {
  /* SCONE EffortMeasure::GetUchida2016, one muscle. */
  const double mass = muscle_mass(p, in.max_isometric_force, in.optimal_fiber_length);
  const double u = in.excitation, a = in.activation;
  const double A = u > a ? u : (u + a) / 2;
  const double u_slow = p.slow_twitch_ratio * std::sin(kHalfPi * u);
  const double u_fast = (1 - p.slow_twitch_ratio) * (1 - std::cos(kHalfPi * u));
  const double r = u == 0 ? 1.0 : u_slow / (u_slow + u_fast);
  const double l = in.fiber_length / in.optimal_fiber_length;
  const double f_iso = in.active_force_length;
  const double am_unscaled = 128 * (1 - r) + 25;
  const double am = l <= 1.0 ? p.aerobic_factor * std::pow(A, 0.6) * am_unscaled
                             : p.aerobic_factor * std::pow(A, 0.6) *
                                   (0.4 * am_unscaled + 0.6 * am_unscaled * f_iso);
  const double vmax_fast = in.max_contraction_velocity;
  const double vmax_slow = in.max_contraction_velocity / 2.5;
  const double alpha_fast = 153 / vmax_fast;
  const double alpha_slow = 100 / vmax_slow;
  const double v_norm = in.fiber_velocity / in.optimal_fiber_length;
  double s;
  if (v_norm <= 0) {
    const double slow = std::min(-alpha_slow * v_norm, 100.0);
    const double fast = alpha_fast * v_norm * (1 - r);
    s = p.aerobic_factor * A * A * (slow * r - fast);
  } else {
    s = p.aerobic_factor * A * 4.0 * alpha_slow * v_norm;
  }
  if (l > 1.0) s *= f_iso;
  const double f_act = std::max(0.0, in.active_fiber_force);
  const double w = -f_act * in.fiber_velocity / mass;
  const double before = am + s + w;
  if (before < 0) s -= before;
  const double heat = std::max(1.0, am + s);
  return (heat + w) * mass;
}

}  // namespace exo::muscle
