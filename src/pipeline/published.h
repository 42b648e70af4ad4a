// The published report of a profile (reports/<profile>/; the paper profile's is committed) and whether it is still
// what this checkout would produce. When a run leaves every stage up to date, the runner copies the run folder's
// record of every stage (config values, committed-input hashes, executable hash, input and output hashes) beside the
// report as reports/<profile>/published.lock. `exo-pipeline status` compares that record with the current config,
// committed inputs and stage executables, stage by stage in run order (a stage downstream of a stale one is stale),
// and marks the report: reports/<profile>/STALE.txt and a banner in its pages, or neither when it is current. It
// needs no run folder, so a fresh clone can ask (docs/paper-run.md).
#pragma once

#include <string>
#include <vector>

#include "pipeline/config.h"
#include "pipeline/state.h"

namespace exo::pipeline {

/// The record's file name in the reports folder.
inline constexpr const char* kPublishedLockFile = "published.lock";

/// <reports_dir>/published.lock.
std::string published_lock_path(const PipelineConfig& config);

/// Writes published.lock from `lock` when every stage of the graph is up to date in it (check_stage) and has
/// published its reports-folder outputs; returns whether it did. A partial or failed run leaves the old record.
bool publish_lock(const PipelineConfig& config, const LockFile& lock, const std::string& bin_dir);

/// Whether the published report is current.
struct PublishedCheck {
  bool present = false;             ///< reports/<profile>/published.lock exists.
  std::vector<std::string> stale;   ///< "<stage>: <reason>", in run order; empty when current.
};

/// Compares published.lock with what the stages would run with now (bin_dir holds the stage executables). A stage
/// is stale when its definition, a config value, a committed input or its executable differs from the record, when
/// its recorded input is not its producer's recorded output, or when a stage it reads from is stale; a published
/// data file (the reports folder's copy of a stage output, pages aside) that differs from the record is too.
PublishedCheck check_published(const PipelineConfig& config, const std::string& bin_dir);

/// Marks the reports folder: with reasons, writes STALE.txt (one reason a line) and replaces the stale marker of
/// every page in `pages` with a banner listing them; with none, removes STALE.txt and the banners.
void mark_reports(const PipelineConfig& config, const std::vector<std::string>& reasons,
                  const std::vector<std::string>& pages);

/// The outputs of `stage` that are present in the reports folder (their names as declared).
std::vector<std::string> published_outputs(const PipelineConfig& config, const StageSpec& stage);

/// The .html and .md outputs of the graph's stages that are present in the reports folder.
std::vector<std::string> published_pages(const PipelineConfig& config);

}  // namespace exo::pipeline
