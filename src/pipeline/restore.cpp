#include "pipeline/restore.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>

#include "core/bits.h"
#include "core/error.h"
#include "core/log_columns.h"
#include "io/atomic_file.h"
#include "io/csv_log.h"
#include "io/data_hash.h"
#include "io/hash.h"
#include "io/provenance.h"
#include "pipeline/folder_lock.h"
#include "pipeline/published.h"
#include "pipeline/runner.h"
#include "pipeline/stage.h"
#include "pipeline/state.h"

namespace exo::pipeline {

namespace fs = std::filesystem;

namespace {

std::string short_hash(const std::string& h) { return h.substr(0, 12); }

/* the first config value that differs between the published record and now, as "key: published A, now B" */
std::string first_config_difference(const std::map<std::string, std::string>& published,
                                    const std::map<std::string, std::string>& now) {
  auto a = published.begin(), b = now.begin();
  while (a != published.end() || b != now.end()) {
    if (b == now.end() || (a != published.end() && a->first < b->first))
      return a->first + ": published " + a->second.substr(0, 80) + ", absent now";
    if (a == published.end() || b->first < a->first)
      return b->first + ": absent in the published run, now " + b->second.substr(0, 80);
    if (a->second != b->second)
      return a->first + ": published " + a->second.substr(0, 80) + ", now " + b->second.substr(0, 80);
    ++a, ++b;
  }
  return {};
}

std::string number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/* the published output of `stage` that is its log (the one .csv of its publish list) */
std::string published_log_name(const StageSpec& stage) {
  for (const std::string& p : stage.publish)
    if (p.ends_with(".csv")) return p;
  throw InputError("stages." + stage.name + ".publish", "publishes no .csv log to replay against");
}

/* why `stage` as configured now is not the published run (config, definition, inputs' data), "" if it is */
std::string compare_with_record(const PipelineConfig& cfg, const StageSpec& s, const StageState& old,
                                const StageState& now, std::map<std::string, std::string>& data) {
  if (now.definition != old.definition) return "its definition in pipeline.yaml (cmd, seed, inputs, outputs, config) differs";
  if (const std::string d = first_config_difference(old.config_values, now.config_values); !d.empty())
    return "config " + d;
  for (const InputRef& in : resolve_inputs(cfg, s)) {
    data[in.written] = io::data_hash(in.path);
    const auto rec = old.input_data.find(in.written);
    /* a record from before data hashes: the file itself must be the published one */
    const bool same = rec != old.input_data.end()
                          ? rec->second == data[in.written]
                          : old.input_hashes.count(in.written) && old.input_hashes.at(in.written) == now.input_hashes.at(in.written);
    if (!same) return "input " + in.written + ": its data differ from the published run's";
  }
  return {};
}

}  // namespace

Replay replay_published_log(const PipelineConfig& config, const StageSpec& stage, const LoadOptions& load,
                                 long long iterations, const std::string& scratch_root, std::FILE* out) {
  const std::string log_name = published_log_name(stage);
  const std::string published = (fs::path(config.reports_dir) / log_name).string();
  if (!io::file_exists(published)) throw InputError(published, "not found: nothing to replay against");
  LoadOptions l = load;
  l.runs_root = (fs::path(scratch_root) / "runs").string();
  l.reports_root = (fs::path(scratch_root) / "reports").string();
  const PipelineConfig scratch = load_pipeline_config(l);
  RunOptions r;
  r.only = upstream_of(scratch, stage.name);
  r.load = l;
  r.out = out;
  if (!r.only.empty()) {
    if (const int rc = run_pipeline(scratch, r); rc != kExitOk)
      throw InputError(stage.name, "the stages it reads from failed in the replay folder (exit " + std::to_string(rc) + ")");
  }
  std::fprintf(out, "replay: retraining %s's first %lld iterations from scratch\n", stage.name.c_str(), iterations);
  std::fflush(out);
  const int rc = run_stage_process(scratch, stage, l, {"--stop-after-iterations", std::to_string(iterations)});
  if (rc != kExitOk) throw InputError(stage.name, "the replay run failed (exit " + std::to_string(rc) + ")");
  const Table want = io::read_csv_log(published);
  const Table got = io::read_csv_log((fs::path(stage_dir(scratch, stage.name)) / log_name).string());
  Replay result;
  result.rows = got.rows.size();
  if (got.columns != want.columns) {
    result.difference = "its columns differ from the published log's";
  } else if (got.rows.size() > want.rows.size()) {
    result.difference = "the published log has " + std::to_string(want.rows.size()) + " rows, the replay " +
                     std::to_string(got.rows.size());
  }
  for (std::size_t r = 0; r < got.rows.size() && result.difference.empty(); ++r) {
    for (std::size_t c = 0; c < got.columns.size(); ++c) {
      if (is_timing_column(got.columns[c]) || same_bits(got.rows[r][c], want.rows[r][c])) continue;
      result.difference = "row " + std::to_string(r + 1) + ", column " + got.columns[c] + ": published " +
                       number_text(want.rows[r][c]) + ", replayed " + number_text(got.rows[r][c]);
      break;
    }
  }
  return result;
}

int restore_published(const PipelineConfig& cfg, const RestoreOptions& o) {
  const std::string record_path = (fs::path(o.published_dir.empty() ? cfg.reports_dir : o.published_dir) /
                                   kPublishedLockFile).string();
  PipelineConfig published_cfg = cfg;  // the published folder in the role of the reports folder (for the replay)
  published_cfg.reports_dir = fs::path(record_path).parent_path().string();
  if (!io::file_exists(record_path))
    throw InputError(record_path, "not found: nothing published to restore (a run that leaves every stage up to "
                                  "date writes it)");
  const LockFile record = load_lock(record_path);
  bool any = false;
  for (const StageSpec& s : cfg.stages) {
    if (s.publish.empty()) continue;
    any = true;
    const auto it = record.stages.find(s.name);
    if (it == record.stages.end()) throw InputError(record_path, "stage " + s.name + " is not in the published record");
    const StageState& old = it->second;
    for (const std::string& output : s.outputs)
      if (std::find(s.publish.begin(), s.publish.end(), output) == s.publish.end())
        throw InputError(cfg.file, "stages." + s.name + ".publish: a restore needs every output of the stage; " +
                                       output + " is not published");
    for (const std::string& name : s.publish) {
      const std::string file = (fs::path(published_cfg.reports_dir) / name).string();
      if (!io::file_exists(file)) throw InputError(file, "not found: the published " + s.name + " output is missing");
      const auto rec = old.output_hashes.find(name);
      const std::string h = io::sha256_file(file);
      if (rec == old.output_hashes.end() || rec->second != h)
        throw InputError(file, "not the recorded " + s.name + " output (SHA-256 " + short_hash(h) + "…, " +
                                   kPublishedLockFile + " records " +
                                   (rec == old.output_hashes.end() ? std::string("none") : short_hash(rec->second) + "…") +
                                   "): changed after it was published; refusing to restore it");
    }
    RunOptions r;
    r.only = upstream_of(cfg, s.name);
    r.load = o.load;
    r.out = o.out;
    if (!r.only.empty()) {
      std::fprintf(o.out, "restore: running the stages %s reads from\n", s.name.c_str());
      if (const int rc = run_pipeline(cfg, r); rc != kExitOk) return rc;
    }
    const FolderLock lock(cfg.runs_dir, kRunLockFile);
    if (!lock.held()) throw InputError(lock.path(), "another run holds this run folder (pid " + lock.holder() + ")");
    const std::string bin = executable_dir();
    StageState now = compute_state(cfg, s, bin);
    std::map<std::string, std::string> data;
    if (const std::string why = compare_with_record(cfg, s, old, now, data); !why.empty())
      throw InputError(cfg.file, s.name + ": not the published run: " + why + " (" + record_path + ")");
    std::string how = "same executable as the published run";
    if (now.exe_hash != old.exe_hash) {
      const std::string exe = stage_executable(cfg, s, bin);
      if (o.replay_iterations < 1)
        throw InputError(exe, "differs from the published run's executable (SHA-256 " + short_hash(old.exe_hash) +
                                  "…); --replay-iterations K retrains its first K iterations to check it");
      std::fprintf(o.out, "restore: %s differs from the published run's executable: replaying %lld iterations\n",
                   s.cmd.c_str(), o.replay_iterations);
      const io::TempFolder scratch("replay");
      const Replay replay =
          replay_published_log(published_cfg, s, o.load, o.replay_iterations, scratch.path(), o.out);
      if (!replay.difference.empty())
        throw InputError(exe, "does not reproduce the published run (" + replay.difference +
                                  "): training changed, so the published result needs a new training run");
      how = "executable " + short_hash(now.exe_hash) + " reproduced the published log's first " +
            std::to_string(replay.rows) + " iterations exactly";
    }
    io::make_dirs(stage_dir(cfg, s.name));
    for (const std::string& name : s.publish)
      io::write_file_atomic((fs::path(stage_dir(cfg, s.name)) / name).string(),
                            io::read_file((fs::path(published_cfg.reports_dir) / name).string()));
    now.output_hashes = old.output_hashes;
    now.input_data = data;
    now.finished = old.finished;
    now.wall_s = old.wall_s;
    now.restored = how + "; restored " + io::utc_now_iso8601();
    LockFile lf = load_lock(lock_path(cfg));
    lf.stages[s.name] = now;
    save_lock(lock_path(cfg), lf);
    std::fprintf(o.out, "restored %s from %s: %s\n", s.name.c_str(), published_cfg.reports_dir.c_str(), how.c_str());
  }
  if (!any) throw InputError(cfg.file, "no stage declares `publish`: nothing to restore");
  return kExitOk;
}

void restore_stale_published(const PipelineConfig& vc, const RunOptions& ro) {
  if (ro.dry_run || !io::file_exists(published_lock_path(vc))) return;
  const LockFile lock = load_lock(lock_path(vc));
  const std::string bin = executable_dir();
  bool stale = false;
  for (const StageSpec& s : vc.stages)
    if (!s.publish.empty() && !check_stage(vc, s, lock, bin, {}).up_to_date) stale = true;
  if (!stale) return;
  RestoreOptions r;
  r.load = ro.load;
  r.out = ro.out;
  try {
    if (restore_published(vc, r) == 0) return;
  } catch (const InputError& e) {
    std::fprintf(ro.out, "restore: the published run in %s cannot be restored (%s); it runs again\n",
                 vc.reports_dir.c_str(), e.what());
  }
}

}  // namespace exo::pipeline
