// Gait measures of one rollout, and their mean ± SD per condition.
//
// Definitions (restated in docs/metrics.md). Times are relative to the episode start; rows before
// skip_initial are ignored. Strides are per leg, heel strike to heel strike (gait_events.h);
// "the window" runs from the first to the last right heel strike that bound a kept stride (or
// over all kept rows when there is no right stride).
// - walking_speed [m/s]: pelvis_tx travel over the window / its duration.
// - stride_time_{r,l} [s]: mean stride duration of each leg; stride_time: mean over the strides
//   of both legs.
// - stride_length_{r,l} [m]: mean pelvis_tx travel during each stride of that leg (= the foot's
//   advance in steady gait); stride_length: mean over the strides of both legs.
// - cadence [steps/min]: 120 / stride_time.
// - stance_{r,l} [%]: mean (toe-off − heel strike) / stride duration × 100 over the strides that
//   have a toe-off.
// - cost_of_transport [J/(kg·m)]: ∫ total metabolic power dt over the window
//   / (body mass × pelvis_tx travel).
// - peak_grf_{r,l} [BW]: mean over that leg's strides of the largest vertical GRF sample in the
//   stride / (m g).
// - rom_<joint> [rad]: for each joint angle, mean over strides (right strides for pelvis_tilt and
//   the right joints, left strides for the left joints) of max − min of the stride resampled at
//   cycle_points.
// - Symmetry, 0 = perfect: symmetry index SI = 200·|R − L| / (R + L) [%] (Robinson et al. 1987)
//   of stride time, stance, peak GRF and the hip/knee/ankle ROM; and
//   profile_rms_<hip|knee|ankle> [rad], the RMS over the cycle of (mean right-stride profile of
//   the right joint − mean left-stride profile of the left joint), both cycles starting at their
//   own heel strike.
// A value that cannot be computed (no stride of that leg) is NaN; summaries count it as missing.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/trajectory.h"
#include "metrics/features.h"
#include "metrics/gait_events.h"

namespace exo::metrics {

/// Settings of the gait measures.
struct GaitOptions {
  double body_mass = 0;                          ///< subject mass [kg]; required (> 0).
  double gravity = 9.80665;                      ///< [m/s²]
  double skip_initial = 0;                       ///< ignore the first seconds of every episode [s].
  GaitEventOptions events;                       ///< heel-strike detection.
  int cycle_points = 101;                        ///< points per resampled stride.
  std::string metabolic_total_column = "total";  ///< column of metabolic_power used as the total.

  /// An "expected …, got …" message when an option is out of range, else nullopt.
  std::optional<std::string> validate() const;
};

/// Left/right symmetry of one rollout; 0 everywhere for a perfectly mirrored gait.
struct GaitSymmetry {
  double stride_time_si = 0;                                                ///< [%]
  double stance_si = 0;                                                     ///< [%]
  double peak_grf_si = 0;                                                   ///< [%]
  double rom_hip_si = 0, rom_knee_si = 0, rom_ankle_si = 0;                 ///< [%]
  double profile_rms_hip = 0, profile_rms_knee = 0, profile_rms_ankle = 0;  ///< [rad]
};

/// Range of motion of each joint angle [rad].
struct RangeOfMotion {
  double pelvis_tilt = 0;
  double hip_flexion_r = 0, knee_angle_r = 0, ankle_angle_r = 0;
  double hip_flexion_l = 0, knee_angle_l = 0, ankle_angle_l = 0;
};

/// The gait measures of one rollout.
struct GaitMetrics {
  int strides_r = 0, strides_l = 0;                                    ///< kept strides per leg.
  double walking_speed = 0;                                            ///< [m/s]
  double stride_time = 0, stride_time_r = 0, stride_time_l = 0;        ///< [s]
  double stride_length = 0, stride_length_r = 0, stride_length_l = 0;  ///< [m]
  double cadence = 0;                                                  ///< [steps/min]
  double stance_r = 0, stance_l = 0;                                   ///< [% of the stride]
  double cost_of_transport = 0;                                        ///< [J/(kg·m)]
  double peak_grf_r = 0, peak_grf_l = 0;                               ///< [BW]
  RangeOfMotion rom;
  GaitSymmetry symmetry;

  /// Every value as a named list with units (for summaries, metrics.json and report.h5).
  std::vector<NamedValue> named() const;
};

/// Symmetry index 200·|r − l| / (r + l) [%]; 0 when both are 0, NaN when either is not finite.
double symmetry_index(double r, double l);

/// Mean over `strides` of the rows of `x` (sampled at `time`) resampled at `points` instants per stride
/// (cycle_instants): points × x.cols(); empty when there is no stride.
RowMatrix mean_cycle(const Eigen::VectorXd& time, const RowMatrix& x,
                     const std::vector<Stride>& strides, int points);

/// The gait measures of `t` (needs q, grf_r, grf_l, metabolic_power). Throws InputError for invalid
/// options or missing blocks.
GaitMetrics compute_gait_metrics(const Trajectory& t, const GaitOptions& options);

/// The gait measures of every rollout of a condition and their mean ± SD.
struct ConditionGait {
  std::vector<GaitMetrics> rollouts;
  std::vector<NamedStat> summary;  ///< per GaitMetrics::named() entry.
};
ConditionGait compute_condition_gait(const std::vector<Trajectory>& rollouts,
                                     const GaitOptions& options);

/// Mean ± SD over rollouts of the per-rollout mean gait cycle (Figure 2's bands): for each rollout,
/// the mean over its strides of `leg` ("r" or "l") of the features resampled at cycle_points; then
/// mean and sample SD over the rollouts that have ≥ 1 stride.
struct CycleProfile {
  std::vector<Feature> features;
  Eigen::VectorXd percent;  ///< 0 … 100 [%], cycle_points entries.
  RowMatrix mean;           ///< cycle_points × features, in the features' units.
  RowMatrix sd;             ///< sample SD over rollouts (0 for one rollout).
  int rollouts = 0;         ///< rollouts with ≥ 1 stride.
};
CycleProfile compute_cycle_profile(const std::vector<Trajectory>& rollouts,
                                   const std::vector<Feature>& features, const std::string& leg,
                                   const GaitOptions& options);

}  // namespace exo::metrics
