#include "pipeline/keep.h"

#include <filesystem>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/data_hash.h"
#include "io/provenance.h"
#include "pipeline/restore.h"
#include "pipeline/stage.h"

namespace exo::pipeline {

namespace fs = std::filesystem;

namespace {

/* the lock's record of a kept stage: as it was run, with the new executable and how it was found to agree */
void record_kept(const PipelineConfig& cfg, const StageSpec& s, const Freshness& f, LockFile& lock,
                 const std::string& how) {
  StageState kept = lock.stages.at(s.name);
  kept.exe_hash = f.current.exe_hash;
  kept.hash = f.current.hash;
  kept.restored = "executable " + f.current.exe_hash.substr(0, 12) + " " + how + "; kept " + io::utc_now_iso8601();
  lock.stages[s.name] = kept;
  save_lock(lock_path(cfg), lock);
}

}  // namespace

/* keep.h. The replay retrains kReplayIterations iterations (restore.h) */
bool keep_by_replay(const PipelineConfig& cfg, const StageSpec& s, const Freshness& f, LockFile& lock,
                    const RunOptions& o, const std::string& tag) {
  if (!f.only_executable || s.publish.empty()) return false;
  PipelineConfig own = cfg;  // the stage's own folder in the role of the published one
  own.reports_dir = stage_dir(cfg, s.name);
  std::fprintf(o.out, "%s: %s; replaying %lld iterations to keep its finished run\n", tag.c_str(), f.reason.c_str(),
               kReplayIterations);
  std::fflush(o.out);
  Replay r;
  try {
    const io::TempFolder scratch("replay");
    r = replay_published_log(own, s, o.load, kReplayIterations, scratch.path(), o.out);
  } catch (const InputError& e) {
    std::fprintf(o.out, "%s: the replay could not run (%s); running the stage\n", tag.c_str(), e.what());
    return false;
  }
  if (!r.difference.empty()) {
    std::fprintf(o.out, "%s: the new executable trains differently (%s); running the stage\n", tag.c_str(),
                 r.difference.c_str());
    return false;
  }
  record_kept(cfg, s, f, lock, "reproduced the first " + std::to_string(r.rows) + " iterations of its log exactly");
  std::fprintf(o.out, "%s: kept (the first %zu iterations replayed exactly)\n", tag.c_str(), r.rows);
  return true;
}

bool keep_by_rerun(const PipelineConfig& cfg, const StageSpec& s, const Freshness& f, LockFile& lock,
                   const RunOptions& o, const std::string& tag) {
  if (!f.only_executable || !s.publish.empty()) return false;
  const auto recorded = lock.stages.find(s.name);
  if (recorded == lock.stages.end() || !(recorded->second.wall_s <= kRerunCheckSeconds)) return false;
  std::fprintf(o.out, "%s: %s; rerunning it in a scratch folder to keep its outputs\n", tag.c_str(), f.reason.c_str());
  std::fflush(o.out);
  try {
    const io::TempFolder scratch("rerun");
    LoadOptions l = o.load;
    l.runs_root = (fs::path(scratch.path()) / "runs").string();
    l.reports_root = (fs::path(scratch.path()) / "reports").string();
    const PipelineConfig sc = load_pipeline_config(l);
    /* the inputs other stages made, copied to where the scratch run folder keeps them */
    const std::vector<InputRef> here = resolve_inputs(cfg, s), there = resolve_inputs(sc, s);
    for (std::size_t i = 0; i < here.size() && i < there.size(); ++i) {
      if (here[i].producer.empty() || here[i].path == there[i].path) continue;
      io::make_dirs(fs::path(there[i].path).parent_path().string());
      io::write_file_atomic(there[i].path, io::read_file(here[i].path));
    }
    if (const int rc = run_stage_process(sc, s, l, {}); rc != kExitOk) {
      std::fprintf(o.out, "%s: the rerun failed (exit %d); running the stage\n", tag.c_str(), rc);
      return false;
    }
    for (const std::string& out : s.outputs) {
      const std::string a = (fs::path(stage_dir(cfg, s.name)) / out).string();
      const std::string b = (fs::path(stage_dir(sc, s.name)) / out).string();
      if (io::data_hash(a) != io::data_hash(b)) {
        std::fprintf(o.out, "%s: the new executable gives other data (%s); running the stage\n", tag.c_str(),
                     out.c_str());
        return false;
      }
    }
  } catch (const InputError& e) {
    std::fprintf(o.out, "%s: the rerun could not run (%s); running the stage\n", tag.c_str(), e.what());
    return false;
  }
  record_kept(cfg, s, f, lock, "gave the same data in a rerun");
  std::fprintf(o.out, "%s: kept (a rerun gave the same data)\n", tag.c_str());
  return true;
}

}  // namespace exo::pipeline
