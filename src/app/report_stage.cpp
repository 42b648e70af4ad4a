#include <algorithm>
#include <cmath>
#include <filesystem>

#include "app/report_facts.h"
#include "app/runs.h"
#include "io/atomic_file.h"
#include "io/encoding.h"
#include "io/hdf5.h"
#include "io/json.h"
#include "io/yaml.h"
#include "pipeline/state.h"
#include "report/report.h"

namespace exo::app {

namespace fs = std::filesystem;

namespace {

bool is_figure_file(const std::string& name) {
  return name.size() > 4 && (name.substr(name.size() - 4) == ".png" || name.substr(name.size() - 4) == ".svg");
}

/* The report's inputs: the stage's provenance, metrics.json (its text returned in `metrics_json`, republished as
   it is), at most one sweep.json, the figures, and the state of every stage from the run folder's lock. */
report::ReportInputs read_report_inputs(const pipeline::StageContext& ctx, std::string& metrics_json) {
  const Node* cfg = ctx.config().root.find("report");
  report::ReportInputs in;
  if (cfg && cfg->find("title")) in.title = cfg->at("title").as_string();
  in.profile = ctx.config().profile;
  in.created = ctx.provenance().start_time;
  in.git_revision = ctx.provenance().git_revision;
  in.config_hash = ctx.provenance().config_hash;
  in.config_yaml = io::to_yaml(ctx.config().root);
  in.seed = ctx.seed();
  in.input_hashes = ctx.provenance().input_hashes;
  for (const std::string& written : ctx.spec().inputs) {
    const std::string path = ctx.input(written);
    const std::string name = fs::path(written).filename().string();
    if (name == "metrics.json") {
      metrics_json = io::read_file(path);
      in.metrics = io::parse_json(metrics_json, path);
      report::check_metrics(in.metrics);
    } else if (name == "sweep.json") {
      if (!in.sweep.is_null()) throw InputError(path, "a second sweep.json among the inputs of " + ctx.spec().name);
      in.sweep = io::load_json_file(path);
      report::check_sweep(in.sweep);
    } else if (is_figure_file(name)) {
      report::Figure f;
      f.name = fs::path(name).stem().string();
      f.mime = name.substr(name.size() - 4) == ".png" ? "image/png" : "image/svg+xml";
      f.bytes = io::read_file(path);
      f.caption = report::figure_caption(name);
      f.source = name;
      report::check_figure(f, path);
      in.figures.push_back(f);
    }
  }
  if (metrics_json.empty())
    throw InputError(ctx.config().file, "stage " + ctx.spec().name + " must read a metrics.json");
  /* the robustness stage's tree joins metrics.json as its `robustness` (the report's tables and the republished
     metrics.json hold it) */
  for (const std::string& written : ctx.spec().inputs)
    if (fs::path(written).filename() == "robustness.json") {
      const std::string path = ctx.input(written);
      const Node r = io::load_json_file(path);
      if (r.is_map() && r.find("enabled") && !r.at("enabled").as_bool()) continue;  // no walks were run
      if (!r.is_map() || !r.find("long_walk") || !r.find("offsets") || !r.find("push"))
        throw InputError(path, "expected the robustness stage's tree (long_walk, offsets, push)");
      if (in.metrics.find("robustness")) throw InputError(path, "metrics.json has a robustness section already");
      in.metrics.set("robustness", r);
      metrics_json = io::to_json(in.metrics, 2) + "\n";
    }
  in.facts = read_run_facts(ctx);
  /* a disabled sweep's figure only says that no sweep was run, which the section says itself: not shown */
  if (!in.sweep.is_null() && !in.sweep.at("enabled").as_bool()) {
    in.figures.erase(std::remove_if(in.figures.begin(), in.figures.end(),
                                    [](const report::Figure& f) { return f.name == "sweep"; }),
                     in.figures.end());
  }
  /* the state of every stage, from the run folder's lock */
  const pipeline::LockFile lock = pipeline::load_lock(pipeline::lock_path(ctx.config()));
  for (const pipeline::StageSpec& s : ctx.config().stages) {
    const auto it = lock.stages.find(s.name);
    in.stages.emplace_back(s.name, it == lock.stages.end() ? "never run" : "finished " + it->second.finished);
  }
  return in;
}

/* report.h5: every metric value per rollout and aggregated, Table 1, figures as datasets, provenance */
void write_report_h5(const pipeline::StageContext& ctx, const report::ReportInputs& in) {
  io::H5Writer h5(ctx.output("report.h5"));
  h5.set_provenance(ctx.provenance());
  io::write_metric_tree(h5, "/metrics", in.metrics);
  if (!in.sweep.is_null()) {
    /* report.h5 holds results only: sweep.json's wall-clock `timing` stays in sweep.json and the text */
    Node sweep = in.sweep;
    sweep.erase("timing");
    io::write_metric_tree(h5, "/sweep", report::sweep_h5_tree(sweep));
  }
  for (const report::Table1Row& r : report::make_table1(in.metrics)) {
    for (std::size_t m = 0; m < 3; ++m) {
      const std::string g = "/table1/" + r.condition + "/" + report::kTable1Metrics[m];
      h5.set_attribute(g, "mean", r.ours[m].mean);
      h5.set_attribute(g, "sd", r.ours[m].sd);
      h5.set_attribute(g, "n", std::int64_t{r.ours[m].n});
      h5.set_attribute(g, "paper_mean", r.paper[m].mean);
      h5.set_attribute(g, "paper_sd", r.paper[m].sd);
    }
  }
  for (const report::Figure& f : in.figures) h5.write_bytes("/figures/" + f.name, f.bytes, f.mime);
  h5.commit();
}

/* publish to reports/<profile>/ (each file atomically), with the figures report.md refers to */
void publish_report(const pipeline::StageContext& ctx, const std::string& dest) {
  io::make_dirs(dest);
  for (const std::string& out : ctx.spec().outputs) {
    io::write_file_atomic((fs::path(dest) / out).string(), io::read_file(ctx.output(out)));
  }
  for (const std::string& written : ctx.spec().inputs) {
    const std::string name = fs::path(written).filename().string();
    if (is_figure_file(name))
      io::write_file_atomic((fs::path(dest) / name).string(), io::read_file(ctx.input(written)));
  }
}

}  // namespace

void run_report(pipeline::StageContext& ctx) {
  std::string metrics_json;
  report::ReportInputs in = read_report_inputs(ctx, metrics_json);
  write_report_h5(ctx, in);
  const std::string md = report::render_markdown(in);
  for (report::Figure& f : in.figures) f.bytes = io::base64_encode(f.bytes);
  const std::string html = report::render_html(in);
  io::write_file_atomic(ctx.output("index.html"), html);
  io::write_file_atomic(ctx.output("report.md"), md);
  io::write_file_atomic(ctx.output("metrics.json"), metrics_json);
  const std::string dest = ctx.config().reports_dir;
  publish_report(ctx, dest);
  const auto t1 = report::make_table1(in.metrics);
  std::string line = "report " + (fs::path(dest) / "index.html").string();
  if (t1.size() == 2) {
    line += ": MSE patho " + report::format_summary(t1[0].ours[0]) + " → corrected " +
            report::format_summary(t1[1].ours[0]);
  }
  ctx.set_summary_line(line);
}

}  // namespace exo::app
