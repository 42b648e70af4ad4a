// Restoring a published run without retraining: `exo-pipeline restore --profile P` seeds P's run folder with the
// outputs that reports/P/ publishes (the stages with a `publish` list: the train stage's policy.ckpt and log.csv)
// and the record that makes the runner see those stages as up to date. A later `exo-pipeline run --profile P`
// then recomputes only what follows them (evaluate → metrics → render → report), in minutes.
//
// A published stage is restored only when this checkout would make the same thing:
//   - its definition and every config value equal the published record's;
//   - the data of each input (io::data_hash: without provenance) equals the published run's; the stages that make
//     those inputs are run first (they are cheap and deterministic);
//   - the published files are the recorded outputs (their SHA-256), so a tampered policy is refused;
//   - its executable is the recorded one, or else the first `replay_iterations` iterations retrained from scratch
//     with this checkout's executable reproduce the published log.csv row for row, every non-timing column bit for
//     bit (a change to training shows in its first iterations).
// Otherwise it refuses, naming the first difference, and leaves the run folder's record of that stage as it was.
#pragma once

#include <cstdio>
#include <string>

#include "pipeline/config.h"
#include "pipeline/runner.h"

namespace exo::pipeline {

/// Iterations retrained to accept another executable of a published or finished training (restore, verify and the
/// runner's keep-by-replay use the one value).
inline constexpr long long kReplayIterations = 12;

/// How a restore runs.
struct RestoreOptions {
  LoadOptions load;              ///< the config, profile, --set and folders (runs_root: where to restore into).
  std::string published_dir;     ///< the published folder to restore from; empty: the config's reports folder.
  long long replay_iterations = kReplayIterations;  ///< iterations retrained when the executable differs (0: refuse instead).
  std::FILE* out = stdout;       ///< progress and the outcome.
};

/// Restores every published stage of `config` into its run folder as above. Returns kExitOk, kExitFailed when a
/// stage it runs fails, or throws InputError naming the first difference (or a missing or tampered published file).
int restore_published(const PipelineConfig& config, const RestoreOptions& options);

/// Before a run: a published run (published.lock in the config's reports folder) whose published stages are not up
/// to date in its run folder (a fresh clone, or a rebuilt executable) is restored as restore_published does (a
/// replay checks a new executable) instead of being retrained. One that cannot be restored (its config changed) is
/// said so on options.out and then runs as any stale stage does. Nothing for a dry run.
void restore_stale_published(const PipelineConfig& config, const RunOptions& options);

/// What a replay found.
struct Replay {
  std::size_t rows = 0;     ///< log rows compared (fewer than asked when the published run had fewer iterations).
  std::string difference;   ///< "row 3, column train/loss: published 0.1234, replayed 0.1235"; "" when none.
};

/// Retrains `stage` from scratch for `iterations` iterations in a run folder under `scratch_root` (the stages it
/// reads from are run there first) and compares its log.csv with the published one (reports/<profile>/log.csv)
/// in every non-timing column. Throws InputError when it cannot run.
Replay replay_published_log(const PipelineConfig& config, const StageSpec& stage, const LoadOptions& load,
                                 long long iterations, const std::string& scratch_root, std::FILE* out);

}  // namespace exo::pipeline
