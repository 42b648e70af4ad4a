#include "pipeline/verify.h"

#include <bit>
#include <chrono>
#include <cstdint>
#include <filesystem>

#include "core/bits.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "io/json.h"
#include "pipeline/restore.h"
#include "pipeline/runner.h"
#include "pipeline/stage.h"

namespace exo::pipeline {

namespace fs = std::filesystem;

namespace {

std::string leaf_text(const Node& n) {
  if (n.is_null()) return "null";
  if (n.is_map()) return "{…}";
  if (n.is_sequence()) return "[…" + std::to_string(n.items().size()) + " items]";
  return n.text().substr(0, 60);
}

void compare_rec(const Node& a, const Node& b, const std::string& key, JsonComparison& c) {
  if (!c.difference.empty()) return;
  const auto differ = [&] {
    c.difference = (key.empty() ? std::string("(the document)") : key) + ": published " + leaf_text(a) +
                   ", recomputed " + leaf_text(b);
  };
  if (a.kind() != b.kind()) return differ();
  if (a.is_map()) {
    if (a.entries().size() != b.entries().size()) {
      /* name the first key one side has and the other lacks */
      const Node& more = a.entries().size() > b.entries().size() ? a : b;
      const Node& less = &more == &a ? b : a;
      for (const auto& e : more.entries())
        if (less.find(e.key) == nullptr) {
          c.difference = (key.empty() ? e.key : key + "." + e.key) + ": only the " +
                         (&more == &a ? "published" : "recomputed") + " one has it";
          return;
        }
      return differ();
    }
    for (std::size_t i = 0; i < a.entries().size(); ++i) {
      const auto& ea = a.entries()[i];
      const auto& eb = b.entries()[i];
      const std::string k = key.empty() ? ea.key : key + "." + ea.key;
      if (ea.key != eb.key) {
        c.difference = k + ": the published key, recomputed " + eb.key;
        return;
      }
      compare_rec(ea.value, eb.value, k, c);
    }
  } else if (a.is_sequence()) {
    if (a.items().size() != b.items().size()) return differ();
    for (std::size_t i = 0; i < a.items().size(); ++i)
      compare_rec(a.items()[i], b.items()[i], key + "[" + std::to_string(i) + "]", c);
  } else if (a.is_scalar()) {
    const bool na = !a.quoted() && a.is_number(), nb = !b.quoted() && b.is_number();
    if (na != nb) return differ();
    if (na) {
      if (!same_bits(a.as_double(), b.as_double())) return differ();
      ++c.numbers;
    } else if (a.text() != b.text() || a.quoted() != b.quoted()) {
      return differ();
    }
  }
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

JsonComparison compare_json(const Node& published, const Node& recomputed) {
  JsonComparison c;
  compare_rec(published, recomputed, "", c);
  return c;
}

int verify_published(const PipelineConfig& cfg, const VerifyOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string published_metrics = (fs::path(cfg.reports_dir) / "metrics.json").string();
  if (!io::file_exists(published_metrics))
    throw InputError(published_metrics, "not found: no published result to verify");
  io::TempFolder scratch("verify");
  if (o.keep) scratch.keep();
  std::fprintf(o.out, "verify: %s in a temporary folder, %s (reports/ and data/runs/ are not touched)\n",
               cfg.reports_dir.c_str(), scratch.path().c_str());
  LoadOptions l = o.load;
  l.runs_root = (fs::path(scratch.path()) / "runs").string();
  l.reports_root = (fs::path(scratch.path()) / "reports").string();
  const PipelineConfig local = load_pipeline_config(l);

  RestoreOptions ro;
  ro.load = l;
  ro.published_dir = cfg.reports_dir;
  ro.replay_iterations = o.replay_iterations;
  ro.out = o.out;
  if (const int rc = restore_published(local, ro); rc != kExitOk) return rc;
  RunOptions run;
  run.load = l;
  run.out = o.out;
  if (const int rc = run_pipeline(local, run); rc != kExitOk) return rc;

  const Node want = io::load_json_file(published_metrics);
  const std::string recomputed_path = (fs::path(local.reports_dir) / "metrics.json").string();
  const Node got = io::load_json_file(recomputed_path);
  const JsonComparison c = compare_json(want, got);
  if (!c.difference.empty()) {
    std::fprintf(o.out, "verify: FAILED: metrics.json differs from the published one at %s\n", c.difference.c_str());
    std::fprintf(o.out, "  (after a change to the evaluation, the metrics or the report: `exo-pipeline restore` + "
                        "`exo-pipeline run` republishes it without retraining)\n");
    return kExitFailed;
  }
  std::fprintf(o.out, "verified: %zu numbers identical (metrics.json of %s, recomputed from the published policy in "
               "%.0f s)\n", c.numbers, cfg.reports_dir.c_str(), seconds_since(t0));
  if (o.retrain_iterations > 0) {
    for (const StageSpec& s : cfg.stages) {
      if (s.publish.empty()) continue;
      const Replay r = replay_published_log(cfg, s, o.load, o.retrain_iterations,
                                            (fs::path(scratch.path()) / "retrain").string(), o.out);
      if (!r.difference.empty()) {
        std::fprintf(o.out, "verify: FAILED: retraining %s does not reproduce the published log: %s\n",
                     s.name.c_str(), r.difference.c_str());
        return kExitFailed;
      }
      std::fprintf(o.out, "verified: the first %zu iterations of %s, retrained from scratch, equal the published "
                   "log.csv in every non-timing column\n", r.rows, s.name.c_str());
    }
  }
  return kExitOk;
}

}  // namespace exo::pipeline
