// What the report stage reads for the run report's Limitations section beyond metrics.json (report/limitations.h):
// the training as the train stage ran it, the model's degrees of freedom, and where the repository's documents lie
// from the report's folder.
#pragma once

#include "pipeline/stage.h"
#include "report/limitations.h"

namespace exo::app {

/// The facts of the report stage `ctx`:
/// - training: when the stage declares the `training` section, its PPO rollout (trainer.ppo.n_steps × envs),
///   epochs, return normalisation and discriminator input as study::make_training_config resolves them, beside
///   rl's defaults (SB3's 2048 steps and 10 epochs) and the paper's D(s). When the stage reads a log.csv (the train
///   stage's), whether the discriminator and the return normalisation were on is read from its columns
///   (disc/..., rollout/reward_scale) and the steps of its first iteration must be n_steps × envs, else an
///   InputError naming the log and both values; without one, a sweep_best reward is an InputError at the reward
///   (its weights, and so the discriminator, are the sweep's).
/// - model: when the stage declares the `model` section, the model's coordinates and whether every joint is planar,
///   a pin about z or a weld.
/// - docs_root: the repository's folder relative to the report's, from the report folder's own path below its last
///   component named `reports` (reports/<profile>/ → "../../"), so that the bytes do not depend on where a clone or
///   a run lies; empty when the path has no such component (documents named, not linked).
report::RunFacts read_run_facts(const pipeline::StageContext& ctx);

}  // namespace exo::app
