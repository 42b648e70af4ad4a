// What the exoskeleton does for the patient (Table 2): per rollout, the metabolic cost, the
// exoskeleton's work and torque per driven joint, left/right symmetry, the gait-cycle RMSE of each
// joint against healthy, and the kinematics the short hamstrings change.
//
// Definitions (restated in docs/metrics.md). Rows before t0 + skip_initial (t0: the episode's
// first sample) are ignored; strides are those of gait.h (gait_events.h, same options).
// - metabolic_cost [W/kg]: the rollout's C of comparison.h (the term behind
//   metabolic_difference), passed in; cost_of_transport [J/(kg·m)], stride_length [m],
//   stride_time [s], peak_grf_si [%]: gait.h's values, passed in. Both metabolic figures are of
//   the model's metabolic power (muscles, Wang2012 incl. basal): the exoskeleton's energy is not in
//   them.
// - Per driven coordinate j (the columns of exo_torque; a leg's coordinate ends in _r or _l), with
//   τ the applied torque [N·m] and ω = qdot_j [rad/s], P = τ·ω [W]:
//   positive_work = mean over that leg's strides of ∫ max(P, 0) dt over the stride / body mass
//   [J/kg]; negative_work = the same of min(P, 0) (≤ 0) [J/kg]; the integrals are of the
//   piecewise-linear interpolant of the samples (integrate_linear), so positive + negative =
//   ∫ P dt. NaN without a stride of that leg.
//   mean_abs_torque, peak_abs_torque [N·m]: mean and largest |τ| over the kept samples;
//   limit_fraction [1]: the share of kept samples with |τ| ≥ torque_limit − limit_tolerance (the
//   sim clamps every command to ±torque_limit, model.simulation.exo_torque_limit).
//   A rollout without an exo_torque block (no exoskeleton) has 0 in all five.
// - step_length_{r,l} [m]: for each stride of that leg, the pelvis_tx travel from the other
//   foot's last heel strike inside the stride to the stride's end (the heel strike that ends the
//   step), mean over strides; stance_time_{r,l} [s]: mean (toe-off − heel strike) over that leg's
//   strides with a toe-off; step_length_si, stance_time_si [%]: symmetry_index (gait.h) of right
//   against left.
// - rmse_<pelvis_tilt|hip|knee|ankle> [deg]: the rollout's mean gait cycle (gait.h mean_cycle,
//   cycle_points) against the healthy reference's (CycleReference: compute_cycle_profile's mean
//   over the healthy rollouts), RMS over the cycle points of both legs pooled (right strides of
//   the right joint against the healthy right cycle, left strides of the left joint against the
//   healthy left cycle; pelvis_tilt on right strides only). NaN unless the rollout and the healthy
//   reference have a stride of each leg (pelvis: a right stride).
// - peak_knee_flexion_swing [deg]: the largest −knee_angle (flexion is negative in the model)
//   from toe-off to the stride's end, mean over the strides with a toe-off of both legs (each
//   leg's own knee).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/trajectory.h"
#include "metrics/features.h"
#include "metrics/gait.h"
#include "metrics/gait_events.h"

namespace exo::metrics {

/// Settings of Table 2.
struct PatientOptions {
  GaitOptions
      gait;  ///< body mass, skip_initial, events, cycle_points: as the gait measures use them.
  /// The exoskeleton's driven coordinates (exo_torque columns, qdot columns), each ending in _r or
  /// _l.
  std::vector<std::string> exo_coordinates = {"hip_flexion_r", "knee_angle_r", "hip_flexion_l",
                                              "knee_angle_l"};
  double torque_limit = 0;        ///< the ± clamp of the applied torque [N·m]; required (> 0).
  double limit_tolerance = 1e-6;  ///< |τ| within this of the limit counts as at it [N·m] (≥ 0).

  /// An "expected …, got …" message when an option is out of range, else nullopt.
  std::optional<std::string> validate() const;
};

/// The exoskeleton at one driven coordinate (definitions above).
struct ExoJoint {
  double positive_work = 0;    ///< [J/kg per stride]
  double negative_work = 0;    ///< [J/kg per stride], ≤ 0
  double mean_abs_torque = 0;  ///< [N·m]
  double peak_abs_torque = 0;  ///< [N·m]
  double limit_fraction = 0;   ///< [1]
};

/// The exoskeleton at `coordinate` over `strides` (that leg's) and the samples from `t_from` on.
/// Throws InputError naming the block and column when exo_torque or qdot lacks the coordinate.
ExoJoint compute_exo_joint(const Trajectory& t, const std::string& coordinate,
                           const std::vector<Stride>& strides, double t_from,
                           const PatientOptions& options);

/// The healthy mean gait cycles the RMSE compares with: cycle_points rows each.
struct CycleReference {
  RowMatrix
      right;  ///< pelvis_tilt, hip_flexion_r, knee_angle_r, ankle_angle_r over right strides [rad].
  RowMatrix left;  ///< hip_flexion_l, knee_angle_l, ankle_angle_l over left strides [rad].
};
/// The mean cycles of the healthy rollouts (compute_cycle_profile's mean); a leg without a stride
/// in any of them has an empty matrix (then every RMSE that needs it is NaN).
CycleReference make_cycle_reference(const std::vector<Trajectory>& healthy,
                                    const GaitOptions& options);

/// Table 2 of one rollout.
struct PatientOutcomes {
  double metabolic_cost = 0;     ///< [W/kg]
  double cost_of_transport = 0;  ///< [J/(kg·m)]
  std::vector<ExoJoint> exo;     ///< per PatientOptions::exo_coordinates.
  double peak_grf_si = 0;        ///< [%]
  double step_length_r = 0, step_length_l = 0, step_length_si = 0;           ///< [m], [m], [%]
  double stance_time_r = 0, stance_time_l = 0, stance_time_si = 0;           ///< [s], [s], [%]
  double rmse_pelvis_tilt = 0, rmse_hip = 0, rmse_knee = 0, rmse_ankle = 0;  ///< [deg]
  double peak_knee_flexion_swing = 0;                                        ///< [deg]
  double stride_length = 0;                                                  ///< [m]
  double stride_time = 0;                                                    ///< [s]

  /// Every value as a named list with units, the exoskeleton's as "exo_<coordinate>_<figure>".
  std::vector<NamedValue> named(const PatientOptions& options) const;
};

/// Table 2 of `t`, whose gait measures are `gait` and whose metabolic cost C is `metabolic_cost`
/// [W/kg] (definitions above). Throws InputError for invalid options or missing blocks.
PatientOutcomes compute_patient_outcomes(const Trajectory& t, const GaitMetrics& gait,
                                         double metabolic_cost, const CycleReference& reference,
                                         const PatientOptions& options);

}  // namespace exo::metrics
