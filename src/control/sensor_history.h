// A short time-stamped history of sensor channels, read back at t − delay with linear
// interpolation: the neural-delay mechanism of SCONE (SensorDelayAdapter::GetValue over
// Storage::GetInterpolatedValue).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "core/state_vector.h"

namespace exo::control {

/// Frames of `channel_count` values at increasing times; keeps only what a read back to `horizon`
/// seconds needs.
class SensorHistory {
 public:
  SensorHistory() = default;
  /// `horizon` [s]: the longest delay that will be read (≥ 0).
  SensorHistory(std::size_t channel_count, double horizon);

  /// Appends a frame at `time` [s]; a time equal to the newest frame's replaces that frame. Times
  /// must not decrease.
  void record(double time, std::span<const double> values);
  /// Removes every frame.
  void clear();

  /// The value of `channel` at `time` [s] as SCONE interpolates it: the newest value after the last
  /// frame, the oldest before the first, else w·v1 + (1 − w)·v0 between the frames around it (a
  /// frame at exactly `time` is returned as it is). Requires at least one frame.
  double value_at(std::size_t channel, double time) const;

  /// Appends the frames as one block (core/state_vector.h: channel count, horizon, frame count, then each
  /// frame's time and values, oldest first): the whole observable state, since reads and pruning depend on the
  /// frames only, not on the ring's layout.
  void save(StateWriter& out) const;
  /// Replaces the frames by a save() block of a history with the same channel count and horizon (InputError
  /// naming the block otherwise, or when its times are not finite and increasing).
  void restore(StateReader& in);

  /// Values per frame.
  std::size_t channel_count() const { return channels_; }
  /// Frames kept now (a few more than horizon / step).
  std::size_t frame_count() const { return count_; }
  /// Whether no frame has been recorded since construction or clear().
  bool empty() const { return count_ == 0; }
  /// The longest delay that reads stay exact for [s].
  double horizon() const { return horizon_; }
  /// Time of the newest frame [s]; requires a frame.
  double newest_time() const;
  /// Time of the oldest frame kept [s]; requires a frame.
  double oldest_time() const;

 private:
  std::size_t slot(std::size_t logical) const { return (head_ + logical) % capacity_; }
  void grow();

  std::size_t channels_ = 0;
  double horizon_ = 0.0;
  std::size_t capacity_ = 0;  ///< frames the ring can hold before it grows.
  std::size_t head_ = 0;      ///< slot of the oldest frame.
  std::size_t count_ = 0;
  std::vector<double> times_;   ///< capacity_ times.
  std::vector<double> values_;  ///< capacity_ × channels_ values, frame-major.
};

}  // namespace exo::control
