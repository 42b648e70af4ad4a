#include "control/sensor_history.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace exo::control {

namespace {
/* Frames older than needed are dropped only once a newer frame is itself older than the horizon,
   with this slack [s] so that reads at exactly t − horizon never fall off the end through rounding.
 */
constexpr double kPruneSlack = 1e-3;
constexpr std::size_t kInitialCapacity = 16;
constexpr std::int64_t kHistoryStateTag = 0x534849;  // "SHI"
constexpr int kHistoryStateVersion = 1;
}  // namespace

SensorHistory::SensorHistory(std::size_t channel_count, double horizon)
    : channels_(channel_count), horizon_(horizon), capacity_(kInitialCapacity) {
  EXO_DEMAND(horizon >= 0.0 && std::isfinite(horizon),
             "sensor history horizon must be finite and >= 0");
  times_.assign(capacity_, 0.0);
  values_.assign(capacity_ * channels_, 0.0);
}

void SensorHistory::clear() {
  head_ = 0;
  count_ = 0;
}

double SensorHistory::newest_time() const {
  EXO_DEMAND(count_ > 0, "empty sensor history");
  return times_[slot(count_ - 1)];
}

double SensorHistory::oldest_time() const {
  EXO_DEMAND(count_ > 0, "empty sensor history");
  return times_[head_];
}

void SensorHistory::grow() {
  std::size_t new_capacity = std::max<std::size_t>(kInitialCapacity, capacity_ * 2);
  std::vector<double> times(new_capacity, 0.0);
  std::vector<double> values(new_capacity * channels_, 0.0);
  for (std::size_t i = 0; i < count_; ++i) {
    std::size_t s = slot(i);
    times[i] = times_[s];
    std::copy_n(values_.begin() + static_cast<std::ptrdiff_t>(s * channels_), channels_,
                values.begin() + static_cast<std::ptrdiff_t>(i * channels_));
  }
  times_ = std::move(times);
  values_ = std::move(values);
  capacity_ = new_capacity;
  head_ = 0;
}

void SensorHistory::record(double time, std::span<const double> values) {
  EXO_DEMAND(values.size() == channels_, "sensor frame has the wrong number of channels");
  EXO_DEMAND(std::isfinite(time), "sensor frame time must be finite");
  if (count_ > 0) {
    double newest = times_[slot(count_ - 1)];
    EXO_DEMAND(time >= newest, "sensor frames must come in non-decreasing time");
    if (time == newest) {
      std::copy(values.begin(), values.end(),
                values_.begin() + static_cast<std::ptrdiff_t>(slot(count_ - 1) * channels_));
      return;
    }
  }
  /* drop the oldest frame while the next one already lies before the horizon */
  double cutoff = time - horizon_ - kPruneSlack;
  while (count_ >= 2 && times_[slot(1)] <= cutoff) {
    head_ = slot(1);
    --count_;
  }
  if (count_ == capacity_) grow();
  std::size_t s = slot(count_);
  times_[s] = time;
  std::copy(values.begin(), values.end(),
            values_.begin() + static_cast<std::ptrdiff_t>(s * channels_));
  ++count_;
}

double SensorHistory::value_at(std::size_t channel, double time) const {
  EXO_DEMAND(count_ > 0, "empty sensor history");
  EXO_DEMAND(channel < channels_, "sensor channel out of range");
  /* first frame later than `time` (upper bound), searched from the newest end */
  std::size_t i1 = count_;
  while (i1 > 0 && times_[slot(i1 - 1)] > time) --i1;
  if (i1 == count_) return values_[slot(count_ - 1) * channels_ + channel];
  if (i1 == 0) return values_[head_ * channels_ + channel];
  std::size_t s0 = slot(i1 - 1);
  std::size_t s1 = slot(i1);
  double t0 = times_[s0];
  double t1 = times_[s1];
  double w1 = (time - t0) / (t1 - t0);
  return w1 * values_[s1 * channels_ + channel] + (1.0 - w1) * values_[s0 * channels_ + channel];
}

void SensorHistory::save(StateWriter& out) const {
  const std::size_t b = out.begin(kHistoryStateTag, kHistoryStateVersion);
  out.put_int(static_cast<std::int64_t>(channels_));
  out.put(horizon_);
  out.put_int(static_cast<std::int64_t>(count_));
  for (std::size_t i = 0; i < count_; ++i) {
    const std::size_t s = slot(i);
    out.put(times_[s]);
    out.put(std::span<const double>(values_.data() + s * channels_, channels_));
  }
  out.end(b);
}

void SensorHistory::restore(StateReader& in) {
  StateReader r = in.block(kHistoryStateTag, kHistoryStateVersion, "sensor history");
  const auto channels = static_cast<std::int64_t>(channels_);
  r.get_int("channels", channels, channels);
  if (r.get() != horizon_) r.fail("horizon differs from the controller's");
  const auto count = static_cast<std::size_t>(
      r.get_int("frames", 0, static_cast<std::int64_t>(r.remaining() / (channels_ + 1))));
  clear();
  while (capacity_ < count) grow();
  for (std::size_t i = 0; i < count; ++i) {
    const double t = r.get_finite("frame time");
    if (i > 0 && !(t > times_[i - 1])) r.fail("frame times do not increase");
    times_[i] = t;
    const std::span<const double> v = r.get(channels_);
    std::copy(v.begin(), v.end(), values_.begin() + static_cast<std::ptrdiff_t>(i * channels_));
  }
  count_ = count;
  r.expect_end();
}

}  // namespace exo::control
