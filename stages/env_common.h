// Shared set-up of the exoskeleton stages (exo-train, exo-evaluate) and bench/train_throughput: a
// subject with its reflex gains as the environment needs them, the expert observations for GAIL,
// and the `training` section.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/node.h"
#include "core/rng.h"
#include "env/exo_env.h"
#include "gait/closed_loop.h"
#include "io/trajectory.h"
#include "rl/config.h"
#include "rl/discriminator.h"
#include "stages/gait_common.h"

namespace exo::stages {

/// A subject walking under its reflex controller: what ExoEnv shares between its instances (not
/// movable: the environments keep references into it).
struct Walking {
  model::ModelSpec spec;
  std::unique_ptr<sim::Model> model;
  control::ControllerSpec controller;
  control::ReflexGains gains;
  model::InitialState init;
};

/// The named subject of the config with the gains of `gains_file` and the controller's initial
/// state.
inline std::unique_ptr<Walking> load_walking(const Node& root, const std::string& base_dir,
                                             const std::string& subject,
                                             const std::string& gains_file) {
  auto w = std::make_unique<Walking>();
  w->spec = load_subject_model(root, base_dir, subject);
  w->model = std::make_unique<sim::Model>(w->spec, load_sim_options(root));
  w->controller = gait::make_controller(*w->model);
  w->gains = load_gains(w->controller.layout, gains_file);
  w->init = find_init(w->spec, controller_initial_state(root), "controller.initial_state");
  return w;
}

/// `n` environments on one walking subject.
inline std::vector<std::unique_ptr<rl::Env>> make_envs(const Walking& w,
                                                       const env::ExoEnvOptions& o, int n) {
  std::vector<std::unique_ptr<rl::Env>> envs;
  for (int i = 0; i < n; ++i)
    envs.push_back(std::make_unique<env::ExoEnv>(*w.model, w.controller, w.gains, w.init, o));
  return envs;
}

/// GAIL expert data from recorded episodes (DESIGN.md layout, q and qdot): observation rows as the
/// env makes them (pelvis_tx zeroed) and, for D(s, s′), the next row of the same episode. The
/// recording interval must be the policy period (`file` names the source in messages).
inline rl::ExpertData make_expert_data(const std::vector<Trajectory>& episodes,
                                       double policy_period, const std::string& file) {
  long n = 0;
  for (const Trajectory& t : episodes) {
    if (t.samples() < 2) throw InputError(file, "an expert episode has fewer than 2 samples");
    const double dt = t.time[1] - t.time[0];
    if (std::abs(dt - policy_period) > 1e-9)
      throw InputError(file, "expert samples every " + std::to_string(dt) +
                                 " s, the policy acts every " + std::to_string(policy_period) +
                                 " s");
    if (t.q.values.cols() != 9 || t.qdot.values.cols() != 9)
      throw InputError(file, "expert q/qdot need 9 columns");
    n += t.samples() - 1;
  }
  if (n == 0) throw InputError(file, "no expert episodes");
  rl::ExpertData d;
  d.observations.resize(sim::kNumObs, n);
  d.next_observations.resize(sim::kNumObs, n);
  long c = 0;
  for (const Trajectory& t : episodes)
    for (Eigen::Index r = 0; r + 1 < t.samples(); ++r, ++c) {
      const auto a = env::expert_observation(&t.q.values(r, 0), &t.qdot.values(r, 0));
      const auto b = env::expert_observation(&t.q.values(r + 1, 0), &t.qdot.values(r + 1, 0));
      for (int i = 0; i < sim::kNumObs; ++i) {
        d.observations(i, c) = a[i];
        d.next_observations(i, c) = b[i];
      }
    }
  return d;
}

/// The `training` section resolved: trainer options (trainer sub-map; reward weights from the named
/// reward configuration), env options, and the stage's own settings.
struct TrainingConfig {
  rl::TrainerOptions trainer;
  env::ExoEnvOptions env;
  std::string subject = "patient";
  std::string gains,
      expert;  ///< the declared inputs (as written) of the gains .par and the expert .h5.
  std::string reward = "gail";
  int envs = 8;
  int env_threads = 0;        ///< resolved: hardware threads when 0 in the config.
  int checkpoint_every = 10;  ///< iterations.
  std::uint64_t seed = 0;     ///< the training seed (trainer.seed; environments: derive_seed(seed, "envs")).
};

inline int hardware_threads() {
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

inline TrainingConfig make_training_config(const Node& t, std::uint64_t seed) {
  TrainingConfig c;
  c.reward = t.get_string("reward", "gail");
  const Node* w = t.at("reward_configs").find(c.reward);
  if (!w)
    t.at("reward").fail("no reward configuration \"" + c.reward + "\" in training.reward_configs");
  /* the named reward configuration becomes the trainer's reward_weights (validated together) */
  Node trainer =
      t.find("trainer") ? t.at("trainer") : Node::make_map(t.mark(), t.path() + ".trainer");
  trainer.set("reward_weights", *w);
  c.trainer = rl::make_trainer_options(trainer);
  /* training.seed: N picks training seed N (networks, actions, minibatches, discriminator, environments), drawn
   * apart from every evaluation seed; absent: the stage's own seed */
  c.seed = seed;
  if (const Node* n = t.find("seed")) {
    const std::int64_t k = n->as_int();
    if (k < 0) n->fail("expected a training seed >= 0, got " + n->describe());
    c.seed = derive_seed(seed, "training_seed_" + std::to_string(k));
  }
  c.trainer.seed = c.seed;
  if (!t.find("trainer") || !t.at("trainer").find("threads"))
    c.trainer.threads = hardware_threads();
  if (const Node* n = t.find("env")) c.env = env::make_env_options(*n);
  c.subject = t.get_string("subject", "patient");
  c.gains = t.at("gains").as_string();
  c.expert = t.at("expert").as_string();
  c.envs = static_cast<int>(t.get_int("envs", 8));
  c.env_threads = static_cast<int>(t.get_int("env_threads", 0));
  if (c.env_threads <= 0) c.env_threads = hardware_threads();
  c.checkpoint_every = static_cast<int>(t.get_int("checkpoint_every", 10));
  return c;
}

}  // namespace exo::stages
