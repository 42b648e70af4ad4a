// SCONE's gait measures (model-spec §4.2, MeasureGait05Grf15 / MeasureGait10Grf15) as pure
// functions of a recorded rollout, plus a target-speed term, and their weighted sum (SCONE
// CompositeMeasure, minimised). Every measure reads the samples of a Trajectory recorded at every
// control step; sums are over samples (SCONE evaluates measures every successful step) and
// integrals use the trapezoidal rule.
#pragma once

#include <string>
#include <vector>

#include "core/trajectory.h"

namespace exo::gait {

/// SCONE Measure threshold semantics: m < threshold → 0; m < threshold + transition → m·(m −
/// threshold) / transition; else m (then × weight by the caller).
double apply_threshold(double m, double threshold, double transition);

/// GaitMeasure options (SCONE GaitMeasure defaults; min_velocity from the scenario).
struct GaitMeasureOptions {
  double min_velocity = 1.0;        ///< [m/s] (MeasureGait10: 1.0, MeasureGait05: 0.5).
  double max_velocity = 299792458;  ///< [m/s] (SCONE default: no upper limit).
  double load_threshold = 0.1;      ///< a step begins when a leg's |GRF| rises to this [BW].
  double min_step_duration = 0.1;   ///< steps closer than this are ignored [s].
  int initiation_steps = 2;         ///< the first steps only set the reference.
};

/// GaitMeasure details.
struct GaitMeasureResult {
  double result = 1;  ///< 1 − Σ(dt·norm) / (Σdt + time lost by early termination), in [0, 2].
  int steps = 0;      ///< steps detected (initiation steps included).
  double measured_time = 0;  ///< Σ dt over the measured steps [s].
};

/// GaitMeasure of SCONE: steps at rising leg-load crossings; per measured step v = Δgait_distance /
/// Δt with gait distance = mean of the two smallest of {x_COM, x_foot_r, x_foot_l}; norm = clamp(1
/// − |p| / max(min_velocity, 0.1), −1, 1) with p the violation of [min, max] velocity; when the
/// episode ended before `max_duration` the missing time counts as norm 0. `body_weight` [N].
GaitMeasureResult compute_gait_measure(const Trajectory& t, double body_weight, double max_duration,
                                       const GaitMeasureOptions& options = {});

/// EffortMeasure Wang2012 with use_cost_of_transport = 1: ∫ metabolic_power dt / (mass · max(1 m,
/// |Δx_COM|)) [J/(kg·m)] (model-spec §2.4). `mass` [kg].
double compute_cost_of_transport(const Trajectory& t, double mass);

/// DofMeasure position range with squared_penalty: mean over samples of (degrees outside [min_deg,
/// max_deg])² of coordinate `coordinate` of t.q [deg²].
double compute_dof_range_penalty(const Trajectory& t, const std::string& coordinate, double min_deg,
                                 double max_deg);

/// DofMeasure force {min 0 max 0 abs_penalty 1}: mean over samples of |limit torque| of
/// `coordinate` (a column of t.limit_torque) [N·m].
double compute_limit_torque_penalty(const Trajectory& t, const std::string& coordinate);

/// ReactionForceMeasure: mean over samples with time ≥ start_time of max(0, (|GRF_r| + |GRF_l|)/BW
/// − max_bw) [BW].
double compute_grf_penalty(const Trajectory& t, double body_weight, double max_bw = 1.5,
                           double start_time = 1.0);

/// Average forward speed of the COM over samples with time ≥ start_time [m/s] (0 with fewer than 2
/// samples).
double compute_average_speed(const Trajectory& t, double start_time = 0.0);


/// Weights and settings of the composite objective (defaults: SCONE MeasureGait10Grf15 + a
/// target-speed term).
struct ObjectiveOptions {
  GaitMeasureOptions gait;
  double max_duration = 10;  ///< the episode length the gait measure expects [s].
  double gait_weight = 100, gait_threshold = 0.05;
  double effort_weight = 0.1;
  double ankle_weight = 0.1, ankle_min_deg = -60, ankle_max_deg = 60;
  double knee_weight = 0.01, knee_threshold = 5;
  double grf_weight = 10, grf_max_bw = 1.5, grf_start_time = 1;
  double target_speed = 0;      ///< [m/s]; ≤ 0: no speed term.
  double speed_weight = 100;    ///< weight of (v_avg − target)² [s²/m²].
  double speed_start_time = 2;  ///< the average speed is taken from this time on [s].
};

/// The weighted terms of the objective (each already thresholded and × weight) and their sum.
struct ObjectiveTerms {
  double gait = 0, effort = 0, ankle = 0, knee = 0, grf = 0, speed = 0;
  double total = 0;                                               ///< sum of the above.
  double raw_gait = 0, cost_of_transport = 0, average_speed = 0;  ///< unweighted values.
  double speed_residual = 0;  ///< √speed_weight·(v_avg − target) (signed; 0 without a target).
  /// Residuals whose squares sum to `total`: sqrt of each non-negative term (speed: √w·(v −
  /// target)).
  std::vector<double> residuals() const;
};

/// Names of the residuals, in residuals() order.
std::vector<std::string> objective_term_names();

/// The objective of one rollout; `mass` [kg], `body_weight` [N].
ObjectiveTerms compute_objective(const Trajectory& t, double mass, double body_weight,
                                 const ObjectiveOptions& options);

}  // namespace exo::gait
