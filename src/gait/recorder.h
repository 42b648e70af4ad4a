// Recording a closed-loop episode row by row into the project's one episode type (exo::Trajectory,
// core/trajectory.h), in DESIGN.md's layout: time, q, qdot (sim::kCoordinateNames), grf_r/l, trunk_velocity,
// metabolic_power (total), excitation, activation, exo_torque, limit_torque, com_position, com_velocity,
// foot_position, force, norm_length, norm_velocity and, under the reflex controller, gait_state; with
// `details`, also the extras cop_r, cop_l, fiber_length and muscle_metabolic_power. Rows are written into
// blocks whose capacity grows geometrically, so recording costs no reallocation per row.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "control/gh2010.h"
#include "core/trajectory.h"
#include "sim/sim.h"

namespace exo::gait {

/// Appends rows of sim::StepOutputs to an exo::Trajectory.
class Recorder {
 public:
  /// Columns named for `muscles` (model actuator order); `details` adds the extras of the header comment.
  explicit Recorder(const std::vector<std::string>& muscles, bool details = false);

  /// Appends one sample: the outputs, the feet's x, the excitations held over the next step and, when given,
  /// the reflex controller's gait states (nullptr: no gait_state block).
  void append(const sim::StepOutputs& o, const std::array<double, 2>& foot_x, std::span<const double> excitation,
              const control::ReflexState* reflex);

  /// Number of samples recorded.
  Eigen::Index samples() const { return n_; }

  /// The episode recorded so far with the given attributes (a copy; the recorder may go on).
  Trajectory trajectory(std::uint64_t seed, bool fell, double duration) const;

 private:
  void grow();
  Trajectory t_;          ///< blocks with `capacity_` rows, the first n_ valid.
  Eigen::Index n_ = 0, capacity_ = 0;
  bool details_ = false;
  bool reflex_ = false;   ///< whether gait_state was recorded (all rows or none).
};

}  // namespace exo::gait
