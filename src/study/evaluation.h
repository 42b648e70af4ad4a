// The paper's comparison of three conditions (the evaluate stage), `episodes` rollouts each with the same seeds
// for every condition (rollout k's seed is gait::episode_seed(seed, k); the env draws its initial offsets from it
// as in training, env/exo_env.h):
//   healthy       the healthy subject under its reflex controller, no exo torque;
//   pathological  the patient under its reflex controller, no exo torque;
//   corrected     the patient with the trained policy's deterministic (mean) action every policy period;
//   pd_tracking   the patient with the PD tracking baseline (study/pd_tracking.h) every policy period.
// (core/conditions.h is the list; a run evaluates the rows whose drive it is given.)
// All three run through the same ExoEnv (zero action = no exo torque, bit-identical to gait::rollout), recorded at
// the policy rate from t = 0 until the duration or a fall. rollouts.h5 holds one group per condition with
// DESIGN.md's episode groups (/healthy/episode_000, ...): every block gait::Recorder records with units and
// columns, and the attributes seed, fell, duration (+ status, average_speed). Its root attribute `duration` is
// the episode duration: the metrics compare every rollout over that same window (a fall held to its end). The
// distances from the healthy gait are the metrics' job alone (one definition of every number).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/conditions.h"
#include "core/fields.h"
#include "core/node.h"
#include "env/exo_env.h"
#include "core/trajectory.h"
#include "io/provenance.h"
#include "rl/trainer.h"
#include "sim/sim.h"
#include "study/pd_tracking.h"
#include "study/robustness_options.h"
#include "study/subject.h"

namespace exo::study {

/// The `evaluation` section, its fields declared once (core/fields.h). The env options come from `training.env`
/// with the episode duration replaced by `duration`.
struct EvaluationOptions {
  int episodes = 10;
  double duration = 10;                       ///< [s]
  std::string healthy_subject = "healthy";
  std::string healthy_gains;                  ///< the stage input (as written).
  std::string patient_subject = "patient";
  std::string patient_gains;
  std::string policy;
  std::string pd_tracking;                    ///< the stage input with the pd_tracking baseline; empty: none.
  RobustnessOptions robustness;               ///< the robustness stage's tests (study/robustness.h).

  template <class A>
  void describe(A& a) {
    a.field("episodes", episodes, "rollouts per condition (the same seeds for each)", in_range(1, 10000));
    a.field("duration", duration, "length of each rollout (ends earlier on a fall)", unit("s"),
            in_range(0, 3600, kOpenMin));
    a.field("healthy_subject", healthy_subject, "subject of the healthy condition");
    a.field("healthy_gains", healthy_gains, "the stage input (as written) with the healthy reflex gains", kRequired);
    a.field("patient_subject", patient_subject, "subject of the pathological and corrected conditions");
    a.field("patient_gains", patient_gains, "the stage input (as written) with the patient's reflex gains",
            kRequired);
    a.field("policy", policy, "the stage input (as written) with the trained policy checkpoint", kRequired);
    a.field("pd_tracking", pd_tracking,
            "the stage input (as written) with the pd_tracking baseline (the tune_pd stage's pd_tracking.h5); "
            "absent: no pd_tracking condition");
    a.field("robustness", robustness,
            "walks the policy never trained on (the robustness stage): a long walk, larger start offsets, pushes");
  }
};

/// The keys of EvaluationOptions as written in pipeline.yaml.
const std::vector<std::string>& evaluation_option_keys();
/// Reads the `evaluation` section (unknown keys are an InputError naming the key; gains and policy required).
EvaluationOptions make_evaluation_options(const Node& section);

/// The env options of the evaluation: `training.env` (`env_section`) with the episode duration replaced by the
/// evaluation's; InputError at `evaluation` (the section) when they do not validate.
env::ExoEnvOptions make_evaluation_env_options(const Node& env_section, const EvaluationOptions& o,
                                               const Node& evaluation);
/// The same from the training's env options already read.
env::ExoEnvOptions make_evaluation_env_options(env::ExoEnvOptions env, const EvaluationOptions& o,
                                               const Node& evaluation);

/// What drives the exoskeleton in a rollout: the trained policy's mean action, the pd_tracking baseline
/// (control::PdTracker with the reference and gains of `pd_tracking`, its torque limit the env's action_scale), or
/// nothing (both null: no exo torque). At most one is set.
struct Drive {
  const rl::SnapshotPolicy* policy = nullptr;
  const PdTracking* pd_tracking = nullptr;
  Drive() = default;
  Drive(const rl::SnapshotPolicy* p) : policy(p) {}  // NOLINT: a policy (or nullptr) is a drive
  explicit Drive(const PdTracking* pd) : pd_tracking(pd) {}
};

/// Perturbations of a rollout beyond the env's start offsets (robustness evaluations): a push (ExoEnv::
/// schedule_push) when `push` is set.
struct RolloutPerturbation {
  std::optional<env::Push> push;
};

/// One rollout of a subject under `drive`, acting every policy period. A non-finite action of the policy is an
/// InputError naming the policy's checkpoint, `label` (the condition and rollout), the action component and the
/// step; the rollout never steps with it.
struct Rollout {
  Trajectory trajectory;  ///< seed, fell and duration set.
  bool fell = false;
  sim::SimStatus status = sim::SimStatus::kOk;
  double duration = 0, speed = 0;  ///< [s], [m/s] (COM x travelled / duration).
  double push_impulse = 0;         ///< [N·s] the push applied (ExoEnv::push_impulse), 0 without one.
  double push_applied_from = 0;    ///< [s] its first pushed control step (NaN without one).
};
Rollout run_rollout(const Subject& subject, const env::ExoEnvOptions& o, std::uint64_t seed, const Drive& drive,
                    const std::string& label = "rollout", const RolloutPerturbation& perturbation = {});

/// The drives a run has: the policy and, where the pd_tracking baseline is part of it, its drive. A condition whose
/// drive is missing is not run.
struct Drives {
  const rl::SnapshotPolicy* policy = nullptr;
  const PdTracking* pd_tracking = nullptr;
};
/// The conditions (core/conditions.h rows, in order) whose drive `drives` has.
std::vector<Condition> conditions_with(const Drives& drives);
/// The drive of `condition` from `drives`.
Drive drive_of(const Condition& condition, const Drives& drives);

/// Per condition: falls, mean speed and mean duration over its rollouts.
struct ConditionSummary {
  std::string name;
  int falls = 0;
  double mean_speed = 0, mean_duration = 0;
};

/// InputError naming `file` (the pd_tracking input) when one of the `episodes` seeds derived from `seed`
/// (gait::episode_seed) is among the pd_tracking tuning's seeds: a reported rollout the tuning has seen.
void check_unseen_by_tuning(const PdTracking& pd, int episodes, std::uint64_t seed, const std::string& file);

/// Runs every condition whose drive `drives` has (header comment) and writes rollouts.h5 to `path` with
/// `provenance`. Throws StopRequested when `stop` returns true.
std::vector<ConditionSummary> run_evaluation(const Subject& healthy, const Subject& patient, const Drives& drives,
                                             const env::ExoEnvOptions& env,
                                             int episodes, std::uint64_t seed, const std::string& path,
                                             const io::Provenance& provenance, const std::function<bool()>& stop);

}  // namespace exo::study
