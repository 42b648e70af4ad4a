// Gait events from the vertical ground reaction force, strides, and time/cycle resampling.
//
// Definitions (restated in docs/metrics.md):
// - Contact detection with hysteresis on one foot's vertical GRF F_y: contact begins when F_y
//   rises to ≥ on_threshold_bw · BW and ends when it falls to < off_threshold_bw · BW (off < on,
//   so noise around one threshold cannot chatter). A foot already loaded at the first sample is
//   in contact, without an event.
// - Debouncing in time: a flight shorter than min_swing_time between two contacts joins them
//   into one (a bounce), then a contact shorter than min_contact_time is dropped (a scuff of the
//   swinging foot). Measured on H0914 reflex walking (exo-sim --par gh2010_init.par): 13–16 ms
//   contact blips in the first strides, which would otherwise split strides.
// - Heel strike = the start of a contact, toe-off = its end; each event time is the linear
//   interpolation of the threshold crossing between the two samples that bracket it (sub-sample
//   accuracy).
// - A stride of one leg = from one of its heel strikes to the next; strides shorter than
//   min_stride_time or longer than max_stride_time are dropped, as are strides starting before
//   `t_from`.
// - Gait cycle 0–100 %: a stride's samples are resampled at `points` equally spaced instants from
//   heel strike (0 %) to the next heel strike (100 %) by linear interpolation in time
//   (ecosystem.md §6: "% gait cycle from heel strike").
#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/trajectory.h"

namespace exo::metrics {

/// Thresholds and limits of gait-event detection.
struct GaitEventOptions {
  /// Contact starts at F_y ≥ this × body weight [1]. Default 0.05 BW.
  double on_threshold_bw = 0.05;
  /// Contact ends at F_y < this × body weight [1]; < on_threshold_bw.
  double off_threshold_bw = 0.02;
  double min_stride_time = 0.4;       ///< shorter strides are dropped [s] (default 0.4 s).
  double max_stride_time = 2.5;       ///< longer strides are dropped [s] (default 2.5 s).
  double min_contact_time = 0.05;     ///< shorter contacts are ignored [s] (default 50 ms).
  double min_swing_time = 0.05;       ///< shorter flights join their contacts [s] (default 50 ms).
  std::string vertical_column = "y";  ///< the vertical column of grf_r / grf_l (OpenSim: y up).

  /// An "expected …, got …" message when the options are inconsistent, else nullopt.
  std::optional<std::string> validate() const;
};

/// Event times of one foot [s], ascending.
struct FootEvents {
  std::vector<double> heel_strikes;  ///< contact starts [s].
  std::vector<double> toe_offs;      ///< contact ends [s].
};

/// One stride of one leg.
struct Stride {
  double start = 0;  ///< heel strike [s].
  double end = 0;    ///< next heel strike of the same foot [s].
  double toe_off = std::numeric_limits<double>::quiet_NaN();  ///< first toe-off inside the stride
                                                              ///< [s] (NaN: none).
  double duration() const { return end - start; }
};

/// Events and strides of both legs.
struct GaitEvents {
  FootEvents right;
  FootEvents left;
  std::vector<Stride> strides_r;
  std::vector<Stride> strides_l;
};

/// Heel strikes and toe-offs of one vertical-force signal sampled at `time` (equal lengths), with
/// thresholds in newtons (0 ≤ off < on) and the debouncing times [s] (≥ 0; 0 = none).
FootEvents detect_foot_events(const Eigen::VectorXd& time, const Eigen::VectorXd& vertical_force,
                              double on_threshold, double off_threshold,
                              double min_contact_time = 0, double min_swing_time = 0);

/// Strides from consecutive heel strikes, filtered by the options' duration limits and `t_from`.
std::vector<Stride> make_strides(const FootEvents& events, const GaitEventOptions& options,
                                 double t_from = -std::numeric_limits<double>::infinity());

/// Events and strides of both feet of `t` (needs grf_r and grf_l); `body_weight` [N] > 0 scales the
/// thresholds. Throws InputError if a GRF block or its vertical column is missing.
GaitEvents compute_gait_events(const Trajectory& t, double body_weight,
                               const GaitEventOptions& options,
                               double t_from = -std::numeric_limits<double>::infinity());

/// Linear interpolation of the rows of `x` (sampled at strictly increasing `time`) at the ascending
/// instants `at`, clamped to the first/last row outside the sampled range. `out` is resized to
/// at.size() × x.cols().
void interpolate_rows(const Eigen::VectorXd& time, const RowMatrix& x, const Eigen::VectorXd& at,
                      RowMatrix& out);

/// `points` (≥ 2) equally spaced instants from stride.start to stride.end (0 %, …, 100 %).
Eigen::VectorXd cycle_instants(const Stride& stride, int points);

}  // namespace exo::metrics
