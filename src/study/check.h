// Config validation with the stages' own readers: for every stage of a resolved pipeline config,
// what its executable would read and refuse, checked before anything runs (`exo-pipeline validate`,
// and `run` / `status` before their first stage). The schema (src/pipeline) checks types and ranges
// key by key; this checks what only the readers and the model know: each stage's sections through
// the very readers its main calls (make_tuning_config, make_expert_options, make_training_config
// with rl::make_trainer_options and env::make_env_options, make_evaluation_options,
// make_metrics_options, read_render_options, sim::make_sim_options), the cross-references (subject
// names, muscle names of the subjects' scalings, tuning.*.free against the controller's parameters,
// reward terms, the initial state, start gains files), the values that only make sense against the
// control step (expert.*.rate, model.simulation.fixed_step, training.env.policy_period), the inputs
// and outputs each stage needs, and sections that are missing. Every error is an InputError with
// file:line:col: where a reader names only a key path, the position is the key's in the config
// (else its nearest ancestor's, or the stage's `config` item naming a missing section).
#pragma once

#include <string>

#include "core/node.h"

namespace exo::study {

/// Checks the resolved config `root` (with its `stages` map; paths relative to `base_dir`) as
/// above; throws the first InputError. Stages whose cmd is not one of the study's executables
/// (exo-tune, exo-expert, exo-train, exo-evaluate, exo-metrics, exo-render) are left to the schema.
void check_config(const Node& root, const std::string& base_dir);

}  // namespace exo::study
