// The environment contract the learner sees, and a vectorised wrapper that steps N instances on worker threads.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "rl/worker_pool.h"

namespace exo::rl {

/// Diagnostics of one step; reward terms are kept apart so that the learner can mix them with its own weights.
struct StepInfo {
  std::vector<double> reward_terms;  ///< one value per Env::reward_term_names(), same order.
};

/// The outcome of Env::step.
struct StepResult {
  std::vector<double> observation;  ///< the next observation (the final one when the episode ended).
  double reward = 0;                ///< the environment's own scalar reward.
  bool terminated = false;          ///< a true end (a fall): no value after it.
  bool truncated = false;           ///< cut by a time limit: the value of `observation` still counts.
  StepInfo info;
};

/// An episodic control task. The environment clips actions to its actuator range itself (the learner passes the
/// unclipped Gaussian sample) and must be deterministic given the reset seed and the action sequence.
class Env {
 public:
  virtual ~Env() = default;
  /// Observation and action widths.
  virtual int observation_size() const = 0;
  virtual int action_size() const = 0;
  /// Names of the reward terms reported in StepInfo, e.g. {"velocity", "grf", "limit"}.
  virtual std::vector<std::string> reward_term_names() const = 0;
  /// Starts an episode; randomness of the initial state comes only from `seed`. Returns the first observation.
  virtual std::vector<double> reset(std::uint64_t seed) = 0;
  /// Applies one action (size action_size()).
  virtual StepResult step(std::span<const double> action) = 0;
  /// The complete mid-episode state as numbers (everything the following steps depend on), or nothing when the
  /// environment cannot provide it (then a resumed training run restarts the episodes in progress instead of
  /// continuing them bit for bit; env::ExoEnv and rl::PointMassEnv provide it).
  virtual std::optional<std::vector<double>> snapshot_state() const { return std::nullopt; }
  /// Restores a state from snapshot_state() of an environment built the same way; a state that does not fit
  /// (another layout, version or size) is an InputError.
  virtual void restore_state(std::span<const double> state) { (void)state; }
  /// The observation of the current state (what the last reset or step returned), where the environment keeps one:
  /// a restored vec env checks its saved observations against it, so a checkpoint cannot feed the policy an
  /// observation the environment never produced.
  virtual std::optional<std::vector<double>> current_observation() const { return std::nullopt; }
};

/// Result arrays of one VecEnv::step (column e belongs to environment e).
struct VecStep {
  Eigen::MatrixXd final_observations;  ///< obs × N: last observation of episodes that ended this step.
  Eigen::VectorXd rewards;             ///< the environments' own rewards.
  Eigen::MatrixXd reward_terms;        ///< terms × N.
  std::vector<std::uint8_t> terminated, truncated;
};

/// What a VecEnv needs to continue exactly where it was.
struct VecEnvState {
  Eigen::MatrixXd observations;         ///< current observations (obs × N).
  std::vector<std::int64_t> episodes;   ///< episodes started so far per environment.
  std::vector<std::vector<double>> env_states;  ///< Env::snapshot_state() per environment (empty if unsupported).
};

/// N environments stepped in parallel; an ended episode is reset at once with the seed
/// derive_seed(seed, "env/<e>/episode/<k>"), so results depend only on seed and N, never on thread timing.
class VecEnv {
 public:
  /// Takes ownership of ≥ 1 environments of identical sizes; `threads` workers step them (env e on worker e mod threads).
  VecEnv(std::vector<std::unique_ptr<Env>> envs, std::uint64_t seed, int threads);

  /// Number of environments, their sizes, reward terms, seed, and access to one of them.
  int size() const { return static_cast<int>(envs_.size()); }
  int observation_size() const { return obs_size_; }
  int action_size() const { return act_size_; }
  const std::vector<std::string>& reward_term_names() const { return term_names_; }
  std::uint64_t seed() const { return seed_; }
  Env& env(int e) { return *envs_[e]; }

  /// Restarts every environment from episode 0.
  void reset();
  /// Current observations (obs × N); after an episode end, the first observation of the next episode.
  const Eigen::MatrixXd& observations() const { return obs_; }
  /// Steps every environment with its column of `actions` (act × N).
  const VecStep& step(const Eigen::MatrixXd& actions);

  /// The seed of episode k of environment e.
  std::uint64_t episode_seed(int e, std::int64_t k) const;

  /// Snapshot for checkpoints; env_states are empty where an environment cannot snapshot itself.
  VecEnvState snapshot() const;
  /// Restores a snapshot; environments without a state are reset into a fresh episode (inexact: only for an Env
  /// that cannot snapshot itself). An environment state that does not fit is an InputError naming
  /// "venv/env_state/<e>".
  void restore(const VecEnvState& state);
  /// True when every environment supports snapshot_state() (resume is then bit-exact).
  bool exact_resume_supported() const;

 private:
  std::vector<std::unique_ptr<Env>> envs_;
  std::uint64_t seed_;
  int obs_size_, act_size_;
  std::vector<std::string> term_names_;
  WorkerPool pool_;
  Eigen::MatrixXd obs_;
  std::vector<std::int64_t> episodes_;
  VecStep step_;
};

}  // namespace exo::rl
