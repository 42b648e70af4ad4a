// A recorded episode as data: named 2-D blocks (rows = time samples) with units and column names,
// matching the HDF5 trajectory layout of DESIGN.md (io/trajectory.h reads and writes it). The one
// episode type of the project: the gait recorder (gait::Recorder) fills it, exo-sim writes it, io
// stores it, metrics and render read it. Every block is optional (empty = not recorded). Plain
// data, no behaviour beyond look-ups and a consistency check.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace exo {

/// Row-major dynamic matrix: one row per time sample (so a block's data pointer is the HDF5
/// row-major layout).
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// The 9 generalized coordinates in DESIGN.md order (columns of `q` and `qdot`; SCONE/sconegym
/// names).
inline constexpr std::array<const char*, 9> kTrajectoryCoordinates = {
    "pelvis_tilt",   "pelvis_tx",     "pelvis_ty",    "hip_flexion_r", "knee_angle_r",
    "ankle_angle_r", "hip_flexion_l", "knee_angle_l", "ankle_angle_l"};

/// One named-column time series: `values` is samples × columns, `columns` names each column.
struct Block {
  std::string units;  ///< UDUNITS-style text ("rad", "N", "m/s", "1"); may be composite ("rad|m").
  /// One name per column of `values` (may be empty only if `values` is).
  std::vector<std::string> columns;
  RowMatrix values;  ///< samples × columns.

  /// True for a block that is not recorded (no values and no columns).
  bool empty() const { return values.size() == 0 && columns.empty(); }
  /// Index of the column called `name`, or -1.
  int find_column(std::string_view name) const;
  /// Index of the column called `name`; throws InputError("<block>", "no column ...") listing the
  /// columns.
  int column(std::string_view block_name, std::string_view name) const;
};

/// A block with `samples` rows of zeros and the given units and columns.
Block make_block(std::string units, std::vector<std::string> columns, Eigen::Index samples);

/// One episode (DESIGN.md "A trajectory in HDF5"). Every non-empty block has one row per entry of
/// `time`. Blocks that an episode does not record (for example `exo_torque` without an exoskeleton)
/// stay empty.
struct Trajectory {
  Eigen::VectorXd time;  ///< sample times [s], strictly increasing.
  Block q;               ///< coordinate values [rad | m], columns kTrajectoryCoordinates.
  Block qdot;            ///< coordinate speeds [rad/s | m/s], columns kTrajectoryCoordinates.
  Block grf_r;  ///< ground reaction force on the right foot [N], columns x, y (vertical), z.
  Block grf_l;  ///< ground reaction force on the left foot [N], columns x, y (vertical), z.
  Block trunk_velocity;   ///< torso COM velocity in ground [m/s], columns x, y, z.
  Block metabolic_power;  ///< whole-body metabolic power [W], one column "total" (Wang2012 incl.
                          ///< basal 1.51·M); per muscle: the extra block muscle_metabolic_power.
  Block excitation;       ///< muscle excitations [1], one column per muscle.
  Block activation;       ///< muscle activations [1], one column per muscle.
  Block exo_torque;       ///< applied exoskeleton torques [N·m], columns = driven coordinates.
  Block limit_torque;     ///< joint-limit torques [N·m], columns = limited coordinates.
  Block com_position;     ///< whole-body COM [m], columns x, y, z.
  Block com_velocity;     ///< whole-body COM velocity [m/s], columns x, y, z.
  Block foot_position;    ///< calcn COM x of the right and left foot [m], columns calcn_r_x, calcn_l_x.
  Block force;            ///< muscle force sensor F_T / F_max [1], one column per muscle.
  Block norm_length;      ///< normalised fibre length l_f / l_opt [1], one column per muscle.
  Block norm_velocity;    ///< normalised fibre velocity v_f / l_opt [1/s], one column per muscle.
  Block gait_state;       ///< reflex controller gait state per leg (control::GaitState numbering) [1], r, l.
  /// Further datasets (cop_r, fiber_length, muscle_metabolic_power, …) by name.
  std::vector<std::pair<std::string, Block>> extra;
  std::int64_t seed = 0;  ///< the episode's seed.
  bool fell = false;      ///< whether the episode ended in a fall.
  double duration = 0;    ///< simulated duration [s].

  Eigen::Index samples() const { return time.size(); }
  /// The extra block called `name`, or nullptr.
  const Block* find_extra(std::string_view name) const;
};

/// The named blocks of a Trajectory in DESIGN.md order, as (dataset name, member) pairs: lets
/// readers, writers and checks iterate over the layout without repeating it.
inline constexpr std::array<std::pair<const char*, Block Trajectory::*>, 17> kTrajectoryBlocks = {{
    {"q", &Trajectory::q},
    {"qdot", &Trajectory::qdot},
    {"grf_r", &Trajectory::grf_r},
    {"grf_l", &Trajectory::grf_l},
    {"trunk_velocity", &Trajectory::trunk_velocity},
    {"metabolic_power", &Trajectory::metabolic_power},
    {"excitation", &Trajectory::excitation},
    {"activation", &Trajectory::activation},
    {"exo_torque", &Trajectory::exo_torque},
    {"limit_torque", &Trajectory::limit_torque},
    {"com_position", &Trajectory::com_position},
    {"com_velocity", &Trajectory::com_velocity},
    {"foot_position", &Trajectory::foot_position},
    {"force", &Trajectory::force},
    {"norm_length", &Trajectory::norm_length},
    {"norm_velocity", &Trajectory::norm_velocity},
    {"gait_state", &Trajectory::gait_state},
}};

/// Why `t` is inconsistent (time not strictly increasing or not finite, a block with the wrong
/// number of rows, column names not matching the column count, an empty or duplicated extra name),
/// or nullopt when it is fine.
std::optional<std::string> validate(const Trajectory& t);

}  // namespace exo
