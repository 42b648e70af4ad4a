// Keeping a finished stage whose only change is a rebuilt executable (state.h: Freshness::only_executable), so that
// a rebuild for a change elsewhere never costs a retraining nor a rerun of everything downstream. Used by the
// runner before it runs a stale stage.
#pragma once

#include <string>

#include "pipeline/runner.h"
#include "pipeline/state.h"

namespace exo::pipeline {

/// A stage whose log can be replayed (a `publish` list with a .csv: the train stage) is kept when the new
/// executable retrains its first kReplayIterations iterations exactly as its log has them. True when kept (the
/// lock records the new executable and how it was checked).
bool keep_by_replay(const PipelineConfig& config, const StageSpec& stage, const Freshness& freshness, LockFile& lock,
                    const RunOptions& options, const std::string& tag);

/// Any other stage whose recorded run took at most kRerunCheckSeconds is rerun into a scratch run folder from
/// copies of its inputs, and kept when every output there has the data (io::data_hash: provenance aside) of its
/// output in the run folder; its outputs, and so every stage downstream, stay as they are. True when kept.
bool keep_by_rerun(const PipelineConfig& config, const StageSpec& stage, const Freshness& freshness, LockFile& lock,
                   const RunOptions& options, const std::string& tag);

/// The longest recorded run that keep_by_rerun checks by rerunning it [s]: a longer one just runs again.
inline constexpr double kRerunCheckSeconds = 600;

}  // namespace exo::pipeline
