#include "pipeline/campaign.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/progress.h"
#include "io/atomic_file.h"
#include "io/csv_log.h"
#include "io/json.h"
#include "pipeline/folder_lock.h"
#include "pipeline/published.h"
#include "pipeline/runner.h"
#include "pipeline/stage.h"

namespace exo::pipeline {

namespace fs = std::filesystem;

namespace {

/* "iteration 40 (327680 of 30000000 steps, 1 %)" from a stage's resume-point log, "" when it has none */
std::string training_progress(const PipelineConfig& vc) {
  for (const StageSpec& s : vc.stages) {
    const std::string log = stage_dir(vc, s.name) + "/work/log.csv";
    if (!io::file_exists(log)) continue;
    std::string out = s.name + ": ";
    try {
      const io::CsvTable t = io::read_csv_log(log);
      /* the rate over the last 20 iterations' training time: one slow iteration barely moves it */
      constexpr std::size_t kRateRows = 20;
      auto column = [&](const char* name) {
        const auto it = std::find(t.columns.begin(), t.columns.end(), name);
        return it == t.columns.end() || t.rows.empty() ? -1 : static_cast<int>(it - t.columns.begin());
      };
      const int c_steps = column("time/total_timesteps"), c_elapsed = column("time/elapsed_s");
      const double steps = c_steps < 0 ? NAN : t.rows.back()[c_steps];
      double fps = NAN;
      if (c_steps >= 0 && c_elapsed >= 0 && t.rows.size() > 1) {
        const auto& first = t.rows[t.rows.size() - 1 - std::min(kRateRows, t.rows.size() - 1)];
        const double dt = t.rows.back()[c_elapsed] - first[c_elapsed], ds = steps - first[c_steps];
        if (dt > 0 && ds > 0) fps = ds / dt;
      }
      if (const int c_fps = column("time/fps"); !std::isfinite(fps) && c_fps >= 0) fps = t.rows.back()[c_fps];
      out += "iteration " + std::to_string(t.rows.size());
      const Node* total = vc.root.find_path("training.trainer.total_steps");
      if (std::isfinite(steps) && total != nullptr) {
        const double n = total->as_double();
        char buf[96];
        std::snprintf(buf, sizeof buf, " (%.0f of %.0f steps, %.0f %%)", steps, n, 100.0 * steps / n);
        out += buf;
        /* at the rate of the last logged iterations */
        if (std::isfinite(fps) && fps > 0) out += ", ETA " + Progress::format_duration(std::max(0.0, n - steps) / fps);
      }
    } catch (const InputError&) {
      out += "a resume point (its log is being written)";
    }
    return out;
  }
  return "";
}

const char* kind_word(VariantState::Kind k) {
  switch (k) {
    case VariantState::Kind::kPublished: return "published";
    case VariantState::Kind::kStale: return "STALE";
    case VariantState::Kind::kRunning: return "running";
    case VariantState::Kind::kInProgress: return "stopped";
    case VariantState::Kind::kToDo: return "to do";
  }
  return "?";
}

}  // namespace

VariantState variant_state(const PipelineConfig& vc, const std::string& bin_dir) {
  VariantState st;
  const std::string progress = training_progress(vc);
  if (const std::string pid = lock_holder(vc.runs_dir, kRunLockFile); !pid.empty()) {
    st.kind = VariantState::Kind::kRunning;
    st.detail = "pid " + pid + (progress.empty() ? "" : ", " + progress);
    return st;
  }
  if (io::file_exists(published_lock_path(vc))) {
    const PublishedCheck c = check_published(vc, bin_dir);
    st.kind = c.stale.empty() ? VariantState::Kind::kPublished : VariantState::Kind::kStale;
    st.detail = c.stale.empty() ? "current" : c.stale.front();
    return st;
  }
  if (!progress.empty()) {
    st.kind = VariantState::Kind::kInProgress;
    st.detail = progress + "; the next run resumes it";
  }
  return st;
}

int print_study_status(const PipelineConfig& cfg, const Study& study, const LoadOptions& load, std::FILE* out) {
  check_variants(cfg, study, load);
  const std::string bin = executable_dir();
  std::size_t counts[5] = {0, 0, 0, 0, 0};
  std::fprintf(out, "study %s: %zu runs (run folders in %s/, reports in %s/)\n", cfg.profile.c_str(),
               study.variants.size(), fs::path(cfg.runs_dir).lexically_relative(cfg.base_dir).c_str(),
               fs::path(cfg.reports_dir).lexically_relative(cfg.base_dir).c_str());
  for (const StudyVariant& v : study.variants) {
    const VariantState st = variant_state(load_variant(load, v), bin);
    ++counts[static_cast<int>(st.kind)];
    std::fprintf(out, "  %-10s %-28s %s\n", kind_word(st.kind), v.name.c_str(), st.detail.c_str());
  }
  std::fprintf(out, "%zu published (%zu stale), %zu running, %zu stopped, %zu to do\n",
               counts[0] + counts[1], counts[1], counts[2], counts[3], counts[4]);
  if (counts[2] + counts[3] + counts[4] > 0)
    std::fprintf(out, "continue: exo-pipeline run --profile %s (resumes a stopped run, publishes each as it ends)\n",
                 cfg.profile.c_str());
  return kExitOk;
}

int verify_study(const PipelineConfig& cfg, const Study& study, const VerifyOptions& o, const std::string& only) {
  std::size_t verified = 0, published = 0;
  bool found = only.empty();
  for (const StudyVariant& v : study.variants) {
    if (!only.empty() && v.name != only) continue;
    found = true;
    const PipelineConfig vc = load_variant(o.load, v);
    if (!io::file_exists(published_lock_path(vc))) continue;
    ++published;
    std::fprintf(o.out, "verify: run %s\n", v.name.c_str());
    VerifyOptions vo = o;
    vo.load = variant_load_options(o.load, v);
    if (const int rc = verify_published(vc, vo); rc != kExitOk) return rc;
    ++verified;
  }
  if (!found) throw InputError("command line", "--run " + only + ": no such run in study " + cfg.profile);
  if (published == 0)
    throw InputError(cfg.reports_dir, "no published run to verify (each run publishes itself when it ends)");
  if (only.empty()) {
    /* the summary is what the published runs' metrics make */
    const std::string path = cfg.reports_dir + "/study.json";
    if (!io::file_exists(path)) throw InputError(path, "not found: the study summary of the published runs");
    const JsonComparison c = compare_json(io::load_json_file(path), study_summary(cfg, study, o.load, nullptr));
    if (!c.difference.empty()) {
      std::fprintf(o.out, "verify: FAILED: %s differs from the summary of the published runs at %s\n", path.c_str(),
                   c.difference.c_str());
      return kExitFailed;
    }
    std::fprintf(o.out, "verified: the study summary (%zu numbers) is the published runs' own\n", c.numbers);
  }
  std::fprintf(o.out, "verified: %zu of %zu runs of study %s (the others are not published yet)\n", verified,
               study.variants.size(), cfg.profile.c_str());
  return kExitOk;
}

int restore_study(const PipelineConfig& cfg, const Study& study, const RestoreOptions& o) {
  std::size_t restored = 0;
  for (const StudyVariant& v : study.variants) {
    RestoreOptions ro = o;
    ro.load = variant_load_options(o.load, v);
    const PipelineConfig vc = load_pipeline_config(ro.load);
    if (!ro.published_dir.empty()) ro.published_dir = (fs::path(o.published_dir) / fs::path(vc.reports_dir).lexically_relative(cfg.reports_dir)).string();
    const std::string from = ro.published_dir.empty() ? vc.reports_dir : ro.published_dir;
    if (!io::file_exists((fs::path(from) / kPublishedLockFile).string())) continue;
    std::fprintf(o.out, "restore: run %s\n", v.name.c_str());
    if (const int rc = restore_published(vc, ro); rc != kExitOk) return rc;
    ++restored;
  }
  std::fprintf(o.out, "restored %zu of %zu runs of study %s\n", restored, study.variants.size(), cfg.profile.c_str());
  return kExitOk;
}

}  // namespace exo::pipeline
