// Up-to-date logic: a stage's state hash over (its resolved config, the content hashes of its inputs, its
// executable's content hash, its declared inputs/outputs and seed), the lock file that records it, and reasons.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "pipeline/config.h"

namespace exo::pipeline {

/// What a stage was (or would be) run with, and what it produced.
struct StageState {
  std::string hash;                                  ///< SHA-256 over everything below except outputs.
  std::map<std::string, std::string> config_values;  ///< flattened resolved config: "training.lr" → canonical value.
  std::map<std::string, std::string> input_hashes;   ///< input as written → SHA-256 of its content.
  std::string exe_hash;                              ///< SHA-256 of the stage executable.
  std::string definition;                            ///< cmd, inputs, outputs and seed as canonical text.
  std::map<std::string, std::string> output_hashes;  ///< output name → SHA-256 (after a successful run).
  /// input as written → io::data_hash (its data without provenance); recorded for published stages (restore.h).
  std::map<std::string, std::string> input_data;
  std::string restored;                              ///< how a restored stage was accepted (restore.h); else "".
  std::string finished;                              ///< UTC time the run finished.
  double wall_s = 0;                                 ///< wall time of the run [s].
};

/// The run folder's record of successful stage runs (data/runs/<profile>/pipeline.lock, JSON).
struct LockFile {
  std::map<std::string, StageState> stages;
};

/// Reads a lock file; a missing one is empty (every stage is then "never run"); one that does not parse is an
/// InputError naming it.
LockFile load_lock(const std::string& path);
/// Writes a lock file atomically.
void save_lock(const std::string& path, const LockFile& lock);
/// <runs_dir>/pipeline.lock.
std::string lock_path(const PipelineConfig& config);

/// Canonical JSON of a config tree for hashing: numbers in shortest round-trip form (3e-4 == 0.0003), map order
/// as written, strings quoted. Comments and formatting never reach it.
std::string canonical_json(const Node& node);

/// The file, beside exo-pipeline, in which the build lists the stage executables a `cmd` may name.
inline constexpr const char* kStageListFile = "exo-stages.list";
/// The stage executables of the build in `bin_dir` (its exo-stages.list); InputError when the list is missing.
std::vector<std::string> stage_executables(const std::string& bin_dir);
/// The path of `stage`'s executable in `bin_dir`; InputError (at the stage's line:col) unless its cmd is one of
/// stage_executables(bin_dir) and exists.
std::string stage_executable(const PipelineConfig& config, const StageSpec& stage, const std::string& bin_dir);

/// The state a stage would run with now. Inputs that do not exist yet are recorded with an empty hash.
/// `bin_dir` holds the stage executables. Throws InputError when the executable is missing.
StageState compute_state(const PipelineConfig& config, const StageSpec& stage, const std::string& bin_dir);

/// Whether a stage is up to date, and why not.
struct Freshness {
  bool up_to_date = false;
  std::string reason;   ///< "up to date", "never run", "config training.lr changed", "input ... changed", ...
  StageState current;   ///< the state it would run with.
  /// Stale only because its executable differs: definition, config and inputs are the recorded ones and every
  /// output is there, as written (a rebuilt exo-train; the runner may keep it by a replay, runner.h).
  bool only_executable = false;
};

/// Compares the current state with the lock. `pending` names stages that will rerun before this one (dry-run):
/// a stage reading their outputs is reported as "after <stage> reruns" unless it is stale for its own reasons.
Freshness check_stage(const PipelineConfig& config, const StageSpec& stage, const LockFile& lock,
                      const std::string& bin_dir, const std::set<std::string>& pending);

}  // namespace exo::pipeline
