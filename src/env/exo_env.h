// The exoskeleton gait environment (rl::Env): a subject (the patient: hamstring l_opt × 0.8)
// walking under its GH2010 reflex controller (gait::Walker, 5 ms control steps) plus four ideal exo
// torque motors driven by the policy, as in the paper and sconegym.
//
// Timing: the policy acts every `policy_period` (10 ms); its torque is held over the policy_period
// / control_step
// (= 2) control steps. Action: 4 numbers in kExoCoordinateNames order (hip_flexion_r, knee_angle_r,
// hip_flexion_l, knee_angle_l); the env clips each to [−1, 1] and multiplies by `action_scale` (50
// N·m).
//
// Observation (18, DESIGN.md order): the 9 coordinate values pelvis_tilt, pelvis_tx, pelvis_ty,
// hip_flexion_r, knee_angle_r, ankle_angle_r, hip_flexion_l, knee_angle_l, ankle_angle_l [rad | m],
// then their 9 speeds [rad/s | m/s]. pelvis_tx's VALUE (slot 1) is always 0: it grows without bound
// while walking, so — like sconegym's `dof_values[1] = 0` — it is zeroed and the dimension stays
// 18; its speed (slot 10, the forward pelvis velocity) is kept. The same zeroing is applied to the
// expert observations (expert_observation()).
//
// Episodes: `episode_duration` (10 s = 1000 policy steps) from the initial state + the gains'
// offsets + offsets drawn from the reset seed (gait::draw_offsets, N(0, offset_std²) on the 7
// non-translational coordinates). Termination (a fall): the simulator's fall (whole-body COM height <
// model.simulation.fall_com_fraction × its height after placement, status kFell), or the torso COM below
// torso_min_height [m]. Truncation: the time
// limit without a fall (not a termination; the learner bootstraps). A simulation failure (NaN,
// blow-up, integrator failure) ends the episode as terminated with the flag reward term
// "sim_failure" = 1 on that step and failures() counting it — never a silent reset; the observation
// returned then is the last valid one.
//
// Reward terms (StepInfo, in reward_term_names() order), evaluated at the end of each policy step:
//   velocity    r_v = exp(−(v − v*)²) for v < v*, else 1 (sconegym gaussian_vel), v = torso COM x
//   velocity,
//               v* = target_velocity (1.2 m/s);
//   grf         r_grf = max(0, |GRF_r + GRF_l| / BW − grf_threshold) (sconegym: total contact force
//   / BW − 1.2); limit       r_limit = mean over the 6 limited leg coordinates of |joint-limit
//   torque| [N·m]; sim_failure 1 on the step that failed, else 0.
// The discriminator term is the trainer's ("disc"); the weights come from config (training.reward).
// The env's own scalar reward is Σ task_weights · terms (used only when the trainer has no
// weights).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "control/gh2010.h"
#include "core/fields.h"
#include "core/node.h"
#include "gait/walker.h"
#include "model/model_spec.h"
#include "rl/env.h"
#include "sim/sim.h"

namespace exo::env {

/// Environment options (the `training.env` config section).
struct ExoEnvOptions {
  double policy_period = 0.01;      ///< [s]; a multiple of the control step.
  double episode_duration = 10;     ///< [s].
  double action_scale = 50;         ///< exo torque per unit action [N·m].
  double offset_std = 0.005;        ///< std of the seed-drawn initial offsets [rad].
  double torso_min_height =
      0.9;  ///< fell when the torso COM is below this [m] (sconegym: 0.9); 0 disables.
  double target_velocity = 1.2;  ///< v* of r_v [m/s].
  double grf_threshold = 1.2;    ///< load above which r_grf counts [BW].
  std::map<std::string, double> task_weights{{"velocity", 10.0}};  ///< env's own scalar reward.
  /// Integrator-work guard (gait::WalkerStart::integrator_step_budget = this × the episode's
  /// control steps): an episode whose state makes the error-controlled integrator crawl ends as a
  /// simulation failure; 0 disables.
  double max_integrator_steps_per_control_step = 50;

  std::optional<std::string> validate() const;
  /// validate(), then what the environment checks against its controller: policy_period a whole multiple of
  /// `control_step` [s]. The message names the key ("policy_period: ...").
  std::optional<std::string> validate_for(double control_step) const;

  /// The config keys (training.env; task_weights and the integrator guard are not config keys).
  template <class A>
  void describe(A& a) {
    a.field("policy_period", policy_period, "the policy acts every this long; a multiple of the 5 ms control step",
            unit("s"), in_range(0, 1, kOpenMin));
    a.field("episode_duration", episode_duration, "episode length (truncation, not a termination)", unit("s"),
            in_range(0, 3600, kOpenMin));
    a.field("action_scale", action_scale, "exo torque per unit action (actions are clipped to [-1, 1])",
            unit("N.m"), in_range(0, 1000, kOpenMin));
    a.field("offset_std", offset_std, "std of the seed-drawn initial coordinate offsets", unit("rad"),
            in_range(0, 0.5));
    a.field("torso_min_height", torso_min_height, "terminated when the torso COM is below this; 0: off", unit("m"),
            in_range(0, 3));
    a.field("target_velocity", target_velocity, "v* of the velocity reward term", unit("m/s"), in_range(0, 10));
    a.field("grf_threshold", grf_threshold, "load above which the grf term counts", unit("BW"), in_range(0, 100));
  }
};

/// Options from a map of the keys ExoEnvOptions::describe declares; missing keys keep the defaults; InputError on
/// unknown keys, values out of range and options that fail validate().
ExoEnvOptions make_env_options(const Node& node);
/// The keys make_env_options reads (pipeline.yaml `training.env`).
const std::vector<std::string>& env_option_keys();

/// Names of the env's reward terms: velocity, grf, limit, sim_failure.
std::vector<std::string> reward_term_names();

/// The three task terms at a step's outputs (exposed for tests): {r_v, r_grf, r_limit}.
std::array<double, 3> task_reward_terms(const sim::StepOutputs& out, double body_weight,
                                        const ExoEnvOptions& options);

/// "action[2] (hip_flexion_l) is NaN at policy step 17 (t = 0.160 s)": the first non-finite component of `action`,
/// for the errors of ExoEnv::step and of the evaluation rollouts (step: the policy step it was meant for, 1-based).
std::string non_finite_action_message(std::span<const double> action, double time, long step);

/// The 18-D observation of outputs (pelvis_tx value zeroed).
std::array<double, sim::kNumObs> make_observation(const sim::StepOutputs& out);
/// The same observation from recorded q and qdot rows (9 each), e.g. of expert trajectories.
std::array<double, sim::kNumObs> expert_observation(const double* q, const double* qdot);

/// A push on the torso for robustness evaluations (never in training): a horizontal force [N] (+: forward, along
/// ground x) at the torso COM over the episode times [start, start + duration) [s]. The env applies it per control
/// step: on every control step that begins at t with start <= t < start + duration (1e-9 s tolerance, so a start on
/// the control-step grid is exact), so its impulse is force × the control steps covered × the control step.
struct Push {
  double start = 0, duration = 0, force = 0;
};

/// The exoskeleton environment. The model, controller, gains and initial state are shared (not
/// owned) and must outlive the environment; one Model may serve many environments on different
/// threads.
class ExoEnv final : public rl::Env {
 public:
  ExoEnv(const sim::Model& model, const control::ControllerSpec& controller,
         const control::ReflexGains& gains, const model::InitialState& init,
         const ExoEnvOptions& options = {});

  int observation_size() const override { return sim::kNumObs; }
  int action_size() const override { return sim::kNumExo; }
  std::vector<std::string> reward_term_names() const override { return env::reward_term_names(); }
  std::vector<double> reset(std::uint64_t seed) override;
  /// A non-finite action component is a std::runtime_error naming it (non_finite_action_message), never an abort.
  rl::StepResult step(std::span<const double> action) override;
  /// The complete state (one block, core/state_vector.h): the episode clock (policy steps), the end flags and
  /// status, the last observation, the failure count and the walker's state (simulation, integrator, controller
  /// state machine and delay buffers). An environment has no random stream of its own: the reset seed draws
  /// the start, and nothing after it is random.
  std::optional<std::vector<double>> snapshot_state() const override;
  /// Continues from snapshot_state() of an environment built from the same model, controller, gains, initial
  /// state and options: the following steps are bit for bit those of the snapshotted environment. A state
  /// that does not fit is an InputError naming its block (the environment must then be reset).
  void restore_state(std::span<const double> state) override;
  /// The last observation (reset's or step's).
  std::optional<std::vector<double>> current_observation() const override {
    return std::vector<double>(last_obs_.begin(), last_obs_.end());
  }

  /// Applies `push` in the current episode (until the next reset(), which clears it). The state of a pushed
  /// episode cannot be snapshotted (sim::save_state demands no held force).
  void schedule_push(const Push& push);
  /// The impulse the episode's push has applied so far [N·s] (∑ force × control step over the pushed steps) and
  /// the episode time of the first pushed control step (NaN before it).
  double push_impulse() const { return push_impulse_; }
  double push_applied_from() const { return push_applied_from_; }

  /// The walker (current outputs, recording).
  const gait::Walker& walker() const { return walker_; }
  /// Policy steps since reset, the maximum per episode, and simulation failures since construction.
  int steps() const { return steps_; }
  int max_steps() const { return max_steps_; }
  long failures() const { return failures_; }
  /// Status that ended the last episode (kOk while running or after a truncation).
  sim::SimStatus end_status() const { return end_status_; }
  /// Whether the last episode ended by a fall (COM or torso criterion).
  bool fell() const { return fell_; }
  /// The torso COM height at the current state [m].
  double torso_height() const;
  const ExoEnvOptions& options() const { return options_; }

 private:
  const control::ControllerSpec& controller_;
  const control::ReflexGains& gains_;
  const model::InitialState& init_;
  ExoEnvOptions options_;
  gait::Walker walker_;
  std::size_t torso_ = 0;
  model::Vec3 torso_com_{};
  int substeps_ = 2, max_steps_ = 1000, steps_ = 0;
  long failures_ = 0;
  bool fell_ = false, done_ = true, started_ = false;
  sim::SimStatus end_status_ = sim::SimStatus::kOk;
  std::array<double, sim::kNumObs> last_obs_{};
  std::vector<double> weights_;  // per reward term
  void apply_push();  // the push's force for the control step that starts now
  std::optional<Push> push_;
  double push_impulse_ = 0, push_applied_from_ = 0;
};

}  // namespace exo::env
