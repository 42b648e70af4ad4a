// Trainer options from a configuration tree (the `training` section of pipeline.yaml, format-free exo::Node).
#pragma once

#include "core/node.h"
#include "rl/trainer.h"

namespace exo::rl {

/// TrainerOptions from a map such as
///   seed: 1, total_steps: 3e7, threads: 2, normalize_observations: true, normalize_rewards: false,
///   reward_clip: 10, episode_window: 100,
///   policy: {actor_hidden: [512, 512], critic_hidden: [512, 512], activation: tanh, initial_std: 0.5},
///   ppo: {learning_rate, anneal_lr, n_steps, n_epochs, minibatch_size, gamma, gae_lambda, clip_range,
///         clip_range_vf, ent_coef, vf_coef, target_kl, normalize_advantage, max_grad_norm, clip_per_network,
///         adam_eps},
///   gail: {enabled, loop_order: discriminator_first | policy_first, warmup_iterations, warmup_updates,
///          discriminator: {input: next_state | state | transition, hidden, activation, penalty: wgan_gp | r1 | none,
///                          penalty_weight, learning_rate, batch_size, updates_per_iteration, reward_epsilon}},
///   reward_weights: {velocity: 10, grf: -3, limit: -0.1, disc: 10}.
/// Missing keys keep the in-class defaults. Throws InputError naming file:line:col and key for unknown keys,
/// wrong types and values that fail validate().
TrainerOptions make_trainer_options(const Node& node);

}  // namespace exo::rl
