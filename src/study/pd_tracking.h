// The pd_tracking baseline's reference (issue 26 part 2): the healthy mean gait cycle of the exoskeleton's four
// joints, which control::PdTracker (control/pd_tracking.h) tracks from each leg's own heel strikes.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "control/pd_tracking.h"
#include "io/hdf5.h"
#include "io/provenance.h"
#include "core/trajectory.h"
#include "metrics/gait.h"

namespace exo::study {

/// The mean gait cycle of hip_flexion and knee_angle (angle and angular velocity) of each leg over the healthy
/// rollouts, from that leg's heel strikes (metrics::compute_cycle_profile with `options`: Figure 2's mean, the
/// 100 % point left out, since the tracker's cycle is periodic), and the rollouts' mean stride time. InputError
/// when a leg has no stride in any rollout.
control::ReferenceCycle healthy_reference_cycle(const std::vector<Trajectory>& healthy,
                                                const metrics::GaitOptions& options);

/// The pd_tracking drive as the tune_pd stage publishes it (pd_tracking.h5) and the evaluation reads it: the
/// reference cycle, the tuned gains and the episode seeds the tuning evaluated on (the evaluation refuses a
/// reported seed among them).
struct PdTracking {
  control::ReferenceCycle reference;
  control::PdGains gains;
  std::vector<std::uint64_t> tuning_seeds;
};

/// Writes `pd` into `w` (the caller commits): /reference/{right,left}_{q,qdot} (points × (hip, knee) [rad], [rad/s])
/// with attribute stride_time [s], /gains attributes kp_hip, kd_hip, kp_knee, kd_knee, and the root attribute
/// tuning_seeds (the seeds as decimal strings, one per line: 64-bit seeds do not fit a double).
void write_pd_tracking(io::H5Writer& w, const PdTracking& pd);
/// The same as a whole file at `path`, atomically, with `provenance`.
void save_pd_tracking(const std::string& path, const PdTracking& pd, const io::Provenance& provenance);
/// Reads a file of save_pd_tracking; InputError naming the file and the object for a missing or malformed part.
PdTracking load_pd_tracking(const std::string& path);

}  // namespace exo::study
