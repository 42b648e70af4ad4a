// Robustness (issue 26 part 3; the robustness stage): walks the policy never trained on, for every patient condition
// of the evaluation (pathological, corrected, pd_tracking) and the healthy subject as the reference, each with its
// falls counted (never dropped):
//   long_walk   `long_duration` s (3× the training horizon) from the env's usual start offsets; Table 1's
//               time-aligned MSE and dissimilarity and the gait-cycle MSE over the whole walk and per `block` s, so
//               a reader sees whether a gait holds and whether it drifts in phase (time − gait-cycle MSE per block);
//   offsets     the evaluation's duration from start offsets `offset_scale` × training.env.offset_std;
//   push        the evaluation's duration with a horizontal force of ±`push_fraction` body weight on the torso
//               (env::Push) for `push_duration` s from a seeded time in [push_earliest, push_latest] on the policy
//               period's grid, forward and backward from the same seed; falls and the time to return within
//               `recovery_tolerance` of the pre-push speed (metrics/push_recovery.h; a rollout that falls, at any
//               time, has not recovered).
// Each test's references are the healthy rollouts of that test that did not fall (compared as the metrics stage
// does: study::comparison_options, falls held to the window). Rollout k of a test uses
// gait::episode_seed(derive_seed(stage seed, test), k): seeds of the stage's own, nothing is selected on them.
// With `enabled` false nothing runs and robustness.json is {enabled: false} (the report then has no Robustness
// section and its Limitations say the walks were not measured). The rollouts are not kept (each is its seed): robustness.h5 and robustness.json hold every rollout's values and
// their mean ± SD.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "core/fields.h"
#include "core/node.h"
#include "io/provenance.h"
#include "study/comparison.h"
#include "study/evaluation.h"
#include "study/robustness_options.h"

namespace exo::study {

/// The push of rollout `episode_seed` (header comment): its start on the policy period's grid and its force
/// (`direction` +1 forward, −1 backward) for a subject of body weight `weight` [N].
env::Push scheduled_push(const RobustnessOptions& o, std::uint64_t episode_seed, double policy_period,
                         double weight, int direction);

/// What the tests run on.
struct RobustnessInputs {
  const Subject* healthy = nullptr;
  const Subject* patient = nullptr;
  Drives drives;
  env::ExoEnvOptions env;  ///< the evaluation's (its duration: the offsets and push tests').
  MetricsOptions metrics;
  std::uint64_t seed = 0;  ///< the stage seed.
};

/// Runs every test (header comment), writes robustness.h5 to `h5_path` with `provenance` and returns the
/// robustness.json tree. Throws StopRequested when `stop` returns true, std::runtime_error when every healthy
/// rollout of a test fell (no reference).
Node run_robustness(const RobustnessInputs& in, const RobustnessOptions& options, const std::string& h5_path,
                    const io::Provenance& provenance, const std::function<bool()>& stop);

}  // namespace exo::study
