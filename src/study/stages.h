// The study's stages, each as its check (validation before anything runs, study/check.h) and its run (what the
// stage executable does, against its stage::View). The registry (app/stages.h) pairs them per executable; the
// stages whose run needs a module the study may not use keep only their check here (exo-sweep: its run farms jobs
// over MPI ranks, app/sweep_stage.cpp).
#pragma once

#include <functional>

#include "core/node.h"
#include "stage/spec.h"
#include "stage/view.h"
#include "study/check.h"
#include "study/evaluation.h"

namespace exo::study {

/// exo-tune: tunes the GH2010 reflex gains of one subject (a `tuning.<run>` section) with src/tune — CMA-ES seed,
/// then Ceres — from a .par start point, verifies the result with a longer walk from every objective start and
/// publishes gains.par and tuning.h5 only when the solve is usable and the gait walks (study::tune_subject; exit 1
/// otherwise, nothing published). The start: tuning.<run>.start, else the first declared .par input, else
/// controller.params.
void check_tune(ConfigCheck& c, const stage::Declaration& s);
void run_tune(stage::View& v);

/// exo-expert: records N closed-loop reflex episodes of one subject (an `expert.<run>` section) with its tuned
/// gains (the stage's .par input) at the policy rate: the .h5 output in DESIGN.md's trajectory layout, episode 0
/// as the .sto output, the gains re-published as the .par output (study::record_expert).
void check_expert(ConfigCheck& c, const stage::Declaration& s);
void run_expert(stage::View& v);

/// exo-train: GAIL + PPO on the exoskeleton environment (src/env) with the expert observations of the `expert`
/// stage (study::train_policy). The `training` section gives the trainer (rl/config.h), the env options, the
/// subject and its gains, the named reward configuration (gail | gail_task, or sweep_best: the sweep stage's
/// selected weights) and the checkpoint interval. Environments are stepped on all cores (env_threads 0 = hardware
/// threads). Resumable: a rerun with the same config and inputs continues from <stage dir>/work/
/// (study/training.h); SIGINT/SIGTERM save a checkpoint first.
void check_train(ConfigCheck& c, const stage::Declaration& s);
void run_train(stage::View& v);

/// exo-evaluate: the paper's comparison of its three conditions and the pd_tracking baseline when
/// evaluation.pd_tracking names its input, `episodes` rollouts each with the same seeds for
/// every condition, into rollouts.h5 (study/evaluation.h defines the conditions, the seeds and the layout). Key
/// figures: per condition falls, mean speed and duration; the distances from the healthy gait are the metrics
/// stage's job alone.
void check_evaluate(ConfigCheck& c, const stage::Declaration& s);
/// What every stage that runs the evaluation's rollouts checks (evaluate, tune_pd, robustness): the `evaluation`
/// section through its reader, the policy period of its env, both subjects, the gains inputs and, with `drives`,
/// the policy and pd_tracking inputs. Returns the options read.
EvaluationOptions check_evaluation_rollouts(ConfigCheck& c, const stage::Declaration& s, bool drives);
void run_evaluate(stage::View& v);

/// exo-tune-pd: the non-learning baseline pd_tracking (study/pd_tuning.h): the four PD gains tuned with CMA-ES on
/// validation seeds for the Table 1 dissimilarity, the tracked cycle from the healthy expert episodes (the .h5
/// input), the subjects and gains of the `evaluation` section; pd_tracking.h5 (study::save_pd_tracking) for the
/// evaluate stage.
void check_tune_pd(ConfigCheck& c, const stage::Declaration& s);
void run_tune_pd(stage::View& v);

/// exo-robustness: walks the policy never trained on (study/robustness.h: a long walk, larger start offsets,
/// pushes) for every condition of the evaluation, with the evaluate stage's inputs and the `evaluation.robustness`
/// settings; robustness.h5 and robustness.json (falls, Table 1's figures per block, push recovery).
void check_robustness(ConfigCheck& c, const stage::Declaration& s);
void run_robustness(stage::View& v);

/// exo-metrics: every condition of the evaluation (rollouts.h5) against the healthy reference — MSE, MAE and the
/// dissimilarity under the time, gait-cycle and DTW alignments, plus gait measures — into metrics.h5 and
/// metrics.json (study::compare_rollouts; definitions in src/metrics/comparison.h and docs/metrics.md).
void check_metrics(ConfigCheck& c, const stage::Declaration& s);
void run_metrics(stage::View& v);

/// exo-render: Figure 1, Figure 2 and the training curves from the evaluation's rollouts.h5 (/healthy,
/// /pathological, /corrected) and, when the stage reads one, the training log (log.csv) and the sweep figure from
/// exo-sweep's sweep.json. The figures' definitions are in src/study/figures.h. `check_sweep`: the report's check
/// of a sweep.json's whole shape (report::check_sweep, which the study may not call itself), so that the figure
/// and the report refuse the same files.
void check_render(ConfigCheck& c, const stage::Declaration& s);
void run_render(stage::View& v, const std::function<void(const Node& sweep)>& check_sweep);

/// exo-sweep's check: the sweep, training, evaluation and metrics sections through their readers, the subjects,
/// the policy period, its outputs and, when enabled, the inputs its jobs read (its run: app/sweep_stage.cpp).
void check_sweep(ConfigCheck& c, const stage::Declaration& s);

}  // namespace exo::study
