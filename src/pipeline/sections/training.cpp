// Schema of the `training` section: GAIL + PPO on the exoskeleton environment (exo-train; study/training.h).
// `trainer` mirrors rl::make_trainer_options (rl/config.h), `env` mirrors env::make_env_options (env/exo_env.h).
#include "pipeline/schema.h"

namespace exo::pipeline {

static Rule env_options_rule() {
  Rule e = Rule::map("the exoskeleton environment (env/exo_env.h)");
  e.add("policy_period", Rule::number("the policy acts every this long; a multiple of the 5 ms control step", "s", 0,
                                      1, true));
  e.add("episode_duration", Rule::number("episode length (truncation, not a termination)", "s", 0, 3600, true));
  e.add("action_scale", Rule::number("exo torque per unit action (actions are clipped to [-1, 1])", "N.m", 0, 1000,
                                     true));
  e.add("offset_std", Rule::number("std of the seed-drawn initial coordinate offsets", "rad", 0, 0.5));
  e.add("torso_min_height", Rule::number("terminated when the torso COM is below this; 0: off", "m", 0, 3));
  e.add("target_velocity", Rule::number("v* of the velocity reward term", "m/s", 0, 10));
  e.add("grf_threshold", Rule::number("load above which the grf term counts", "BW", 0, 100));
  return e;
}

namespace {

/* layer widths: integers in [1, 65536], checked by rl::make_trainer_options when exo-pipeline validates */
Rule int_list(std::string doc) { return Rule::number_list(std::move(doc) + "; integers in [1, 65536]", "1"); }

Rule trainer_rule() {
  Rule p = Rule::map("actor-critic networks");
  p.add("actor_hidden", int_list("hidden widths of the actor (paper: 512, 512)"));
  p.add("critic_hidden", int_list("hidden widths of the critic (paper: 512, 512)"));
  p.add("activation", Rule::one_of("hidden nonlinearity", {"tanh", "relu"}));
  p.add("initial_std", Rule::number("initial action std", "1", 0, 10, true));
  Rule o = Rule::map("PPO (SB3 names)");
  o.add("learning_rate", Rule::number("Adam step size", "1", 0, 1, true));
  o.add("anneal_lr", Rule::boolean("linear decay of the learning rate to 0"));
  o.add("n_steps", Rule::integer("steps per environment per iteration", 1, 1e7));
  o.add("n_epochs", Rule::integer("passes over the rollout per iteration", 1, 1000));
  o.add("minibatch_size", Rule::integer("samples per gradient step", 1, 1e7));
  o.add("gamma", Rule::number("discount factor", "1", 0, 1));
  o.add("gae_lambda", Rule::number("GAE lambda", "1", 0, 1));
  o.add("clip_range", Rule::number("surrogate clip", "1", 0, 10, true));
  o.add("clip_range_vf", Rule::number("value clip; <= 0 off", "1", -1, 1e6));
  o.add("ent_coef", Rule::number("entropy bonus weight", "1", 0, 10));
  o.add("vf_coef", Rule::number("value-loss weight", "1", 0, 100));
  o.add("target_kl", Rule::number("early stop when approx-KL > 1.5 × this; <= 0 off", "1", -1, 100));
  o.add("normalize_advantage", Rule::boolean("per-minibatch advantage standardisation"));
  o.add("max_grad_norm", Rule::number("global gradient-norm clip", "1", 0, 1e6));
  o.add("clip_per_network", Rule::boolean("clip the actor's and the critic's gradient norms to max_grad_norm "
                                          "separately (default false: one global clip)"));
  o.add("adam_eps", Rule::number("Adam epsilon", "1", 0, 1, true));
  Rule d = Rule::map("the GAIL discriminator");
  d.add("input", Rule::one_of("what D scores: next_state D(s') (default; the reward depends on the action), "
                               "state D(s) (the paper's literal reading), transition D(s, s')",
                               {"next_state", "state", "transition"}));
  d.add("hidden", int_list("hidden widths (paper: 64, 64)"));
  d.add("activation", Rule::one_of("hidden nonlinearity", {"tanh", "relu"}));
  d.add("penalty", Rule::one_of("gradient penalty", {"wgan_gp", "r1", "none"}));
  d.add("penalty_weight", Rule::number("penalty lambda", "1", 0, 1e6));
  d.add("learning_rate", Rule::number("Adam step size", "1", 0, 1, true));
  d.add("batch_size", Rule::integer("expert and policy samples per update", 1, 1e7));
  d.add("updates_per_iteration", Rule::integer("Adam steps per PPO iteration", 0, 1e6));
  d.add("reward_epsilon", Rule::number("epsilon in -log(1 - D + epsilon)", "1", 0, 1));
  Rule g = Rule::map("GAIL");
  g.add("enabled", Rule::boolean("train a discriminator (needed by the disc reward weight)"));
  g.add("loop_order", Rule::one_of("when D is fitted", {"discriminator_first", "policy_first"}));
  g.add("warmup_iterations", Rule::integer("first iterations with warmup_updates D steps", 0, 1e6));
  g.add("warmup_updates", Rule::integer("D steps per warm-up iteration", 0, 1e6));
  g.add("discriminator", d);
  Rule t = Rule::map("the trainer (rl/config.h)");
  t.add("total_steps", Rule::integer("environment steps, all environments together", 1, 1e12));
  t.add("threads", Rule::integer("workers of the PPO gradient; absent: hardware threads (results do not depend on it)", 1, 1024));
  t.add("normalize_observations", Rule::boolean("running normaliser of the policy input"));
  t.add("normalize_rewards", Rule::boolean("scale rewards by the running return std"));
  t.add("reward_clip", Rule::number("clip of scaled rewards", "1", 0, 1e9, true));
  t.add("episode_window", Rule::integer("episodes averaged in ep_rew_mean", 1, 1e6));
  t.add("policy", p);
  t.add("ppo", o);
  t.add("gail", g);
  return t;
}

}  // namespace

Rule training_section() {
  Rule t = Rule::map("GAIL + PPO on the exoskeleton environment (exo-train)");
  t.add("subject", Rule::string("the walking subject (a name of the subjects section; the paper: patient)"));
  t.add("gains", Rule::string("the stage input (as written in its inputs) with the subject's reflex gains (.par)"));
  t.add("expert", Rule::string("the stage input (as written) with the expert trajectories (.h5, policy rate)"));
  t.add("reward", Rule::string("the reward configuration used (a key of reward_configs: gail, gail_task), or "
                               "sweep_best: the sweep stage's selected weights (from `selection`)"));
  t.add("selection", Rule::string("the stage input (as written) with the sweep's selected.json (sweep/selected.json); "
                                  "read only when reward is sweep_best"));
  t.add("reward_configs",
        Rule::map_of("named reward weights by term (velocity, grf, limit, sim_failure, disc)",
                     Rule::map_of("weight per reward term", Rule::number("weight of the term", "1"))));
  t.add("seed", Rule::integer("training seed N (networks, actions, minibatches, discriminator, environments): "
                             "derived from the stage seed and N; absent: the stage seed itself", 0, 1e9));
  t.add("envs", Rule::integer("parallel environments", 1, 4096));
  t.add("env_threads", Rule::integer("threads stepping the environments; 0: all cores (results do not depend on it)", 0, 1024));
  t.add("checkpoint_every", Rule::integer("iterations between checkpoints (resume points); 0: only at the end", 0,
                                          1e9));
  t.add("snapshot_steps",
        Rule::number_list("step counts (ascending) at which the policy is also kept, in the stage's snapshots.ckpt "
                          "output: a budget curve from one run (without trainer.ppo.anneal_lr nothing depends on "
                          "total_steps, so the snapshot at N steps is the policy a run of N steps publishes)",
                          "1"));
  t.add("env", env_options_rule());
  t.add("trainer", trainer_rule());
  return t;
}

}  // namespace exo::pipeline
