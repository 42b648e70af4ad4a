// `exo-pipeline verify`: does this checkout still compute the published result? In a temporary folder (never
// reports/ or data/runs/), it restores the published run (restore.h), reruns every stage after the restored ones,
// and compares every number of the recomputed metrics.json with the published one, bit for bit (metrics.json
// writes each number in its shortest round-trip form). With retrain_iterations K it also retrains the published
// stage's first K iterations from scratch and compares them with the published log.csv.
#pragma once

#include <cstdio>
#include <string>

#include "core/node.h"
#include "pipeline/config.h"
#include "pipeline/restore.h"

namespace exo::pipeline {

/// How a verification runs.
struct VerifyOptions {
  LoadOptions load;                  ///< config, profile and --set; its runs and reports roots are replaced.
  long long retrain_iterations = 0;  ///< > 0: also retrain this many iterations and compare the log.
  long long replay_iterations = kReplayIterations;  ///< the restore's replay when an executable differs (restore.h).
  bool keep = false;                 ///< keep the temporary folder (its path is printed).
  std::FILE* out = stdout;
};

/// The outcome of comparing two JSON documents' leaves.
struct JsonComparison {
  std::size_t numbers = 0;  ///< numbers compared (all equal when `difference` is empty).
  std::string difference;   ///< "key: published A, recomputed B" for the first difference; "" when none.
};

/// Compares `recomputed` with `published` leaf by leaf in document order: the same keys and list lengths, numbers
/// with the same bits, the same strings, booleans and nulls.
JsonComparison compare_json(const Node& published, const Node& recomputed);

/// Runs the verification; returns 0 when everything compared is identical (printing "verified: N numbers
/// identical ..."), 1 when something differs (naming the first difference), or another exit code of a stage.
int verify_published(const PipelineConfig& config, const VerifyOptions& options);

}  // namespace exo::pipeline
