// A recorded episode as named-column time series with units (STYLE.md `Trajectory`): one Series per
// quantity, the DESIGN.md HDF5 dataset names, rows = samples. Plain data; io writes it, gait fills
// it, metrics read it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/trajectory.h"

namespace exo::gait {

/// One quantity sampled over time: rows × columns, row-major.
struct Series {
  std::string name;                  ///< dataset name ("q", "grf_r", ...).
  std::string unit;                  ///< SI unit text ("rad|m", "N", "W", "1").
  std::vector<std::string> columns;  ///< one name per column.
  std::vector<double> values;        ///< rows × columns.size(), row-major.

  std::size_t cols() const { return columns.size(); }
  std::size_t rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
  /// Value at (row, col); bounds are EXO_DEMANDed.
  double at(std::size_t row, std::size_t col) const;
  /// The column index of `column`, or −1.
  int find_column(const std::string& column) const;
  /// Appends one row (size must equal cols()).
  void append(std::span<const double> row);
  /// A copy of one column.
  std::vector<double> column(std::size_t col) const;
};

/// The per-sample record of a closed-loop rollout (legs: r then l; coordinates in
/// sim::kCoordinateNames order).
struct Trajectory {
  Series time;            ///< [s] (1 column).
  Series q;               ///< coordinate values [rad | m].
  Series qdot;            ///< coordinate speeds [rad/s | m/s].
  Series grf_r, grf_l;    ///< ground reaction force on each foot, ground frame x, y, z [N].
  Series trunk_velocity;  ///< torso COM velocity x, y, z [m/s].
  Series com_position;    ///< whole-body COM x, y, z [m].
  Series com_velocity;    ///< whole-body COM velocity x, y, z [m/s].
  Series foot_position;   ///< calcn COM x of the right and left foot [m] (GaitMeasure step length).
  Series metabolic_power;  ///< Wang2012 total incl. basal 1.51·M [W] (1 column).
  Series excitation;       ///< per muscle [1].
  Series activation;       ///< per muscle [1].
  Series force;            ///< muscle force sensor F_T / F_max per muscle [1].
  Series norm_length;      ///< l_f / l_opt per muscle [1].
  Series norm_velocity;    ///< v_f / l_opt per muscle [1/s].
  Series limit_torque;     ///< coordinate-limit torques per sim::kLimitCoordinateNames [N·m].
  Series exo_torque;       ///< applied exo torques per sim::kExoCoordinateNames [N·m].
  Series gait_state;       ///< controller gait state per leg (control::GaitState numbering) [1].

  /// Every series, in the order above (for writers and checks).
  std::vector<const Series*> all() const;
  /// Number of samples.
  std::size_t rows() const { return time.rows(); }
};

/// An empty trajectory with the columns named for `muscles` (model actuator order).
Trajectory make_trajectory(const std::vector<std::string>& muscles);

/// The episode as the core data type that io::write_trajectory publishes (DESIGN.md layout): time,
/// the named blocks (q, qdot, grf_r, grf_l, trunk_velocity, metabolic_power, excitation,
/// activation, exo_torque, limit_torque) and every other series (com_position, com_velocity,
/// foot_position, force, norm_length, norm_velocity, gait_state) as extras, with the same units and
/// columns; seed, fell and duration as given.
exo::Trajectory to_episode(const Trajectory& t, std::uint64_t seed, bool fell, double duration);

}  // namespace exo::gait
