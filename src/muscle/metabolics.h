// Metabolic power per muscle exactly as SCONE's EffortMeasure (scone-core
// src/sconelib/scone/measures/EffortMeasure.cpp; model-spec §2.4): Wang et al. 2012 (default) and
// Uchida et al. 2016 (Umberger 2003/2010 with Uchida's updates). Pure functions, no model access.
#pragma once

namespace exo::muscle {

/// EffortMeasure constants (SCONE defaults).
struct MetabolicParams {
  double specific_tension = 0.25e6;  ///< σ [Pa]; muscle mass m = F_max/σ · ρ · l_opt.
  double muscle_density = 1059.7;    ///< ρ [kg/m^3].
  double slow_twitch_ratio = 0.5;    ///< r [-] (default_muscle_slow_twitch_ratio).
  double aerobic_factor = 1.5;       ///< Uchida2016 only [-].
};

/// The instantaneous muscle quantities the models need.
struct MetabolicInput {
  double max_isometric_force = 0;        ///< F_max [N].
  double optimal_fiber_length = 0;       ///< l_opt [m].
  double max_contraction_velocity = 10;  ///< v_max [l_opt/s] (Uchida2016 only).
  double excitation = 0;                 ///< u [-].
  double activation = 0;                 ///< a [-].
  double fiber_length = 0;               ///< l_f [m].
  double fiber_velocity = 0;             ///< v_ce [m/s] (negative = shortening).
  double force = 0;                      ///< muscle (tendon) force F [N].
  double active_fiber_force = 0;         ///< F_act = F_max a fL fV [N].
  double active_force_length = 1;        ///< fL(l_f/l_opt) [-] (Uchida2016 only).
};

/// Muscle mass m = F_max / σ · ρ · l_opt [kg].
double muscle_mass(const MetabolicParams& p, double max_isometric_force,
                   double optimal_fiber_length);

/// Wang2012 power of one muscle [W]: m f_a(u) + m g(l̃) f_m(a) + max(0, −0.25 F v_ce) + max(0,
/// −F_act v_ce).
double compute_wang2012_power(const MetabolicParams& p, const MetabolicInput& in);
/// Wang2012 basal power 1.51 · M [W] for a model of mass M [kg].
double wang2012_basal_power(double model_mass);

/// Uchida2016 power of one muscle [W] (heat ≥ 1 W/kg, negative totals absorbed into shortening
/// heat).
double compute_uchida2016_power(const MetabolicParams& p, const MetabolicInput& in);
/// Uchida2016 basal power 1.2 · M [W].
double uchida2016_basal_power(double model_mass);

}  // namespace exo::muscle
