// exo-metrics → exo-report end to end on synthetic rollouts (three conditions of a closed-form walker), through
// the real runner: Table 1 values, ordering (corrected between healthy and pathological), a self-contained
// index.html, report.h5 readable in h5py with the table, and the report marked stale when its inputs change.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "io/atomic_file.h"
#include "io/hdf5.h"
#include "io/json.h"
#include "io/trajectory.h"
#include "io/yaml.h"
#include "metrics/synthetic_walker.h"
#include "report/report.h"
#include "report/study.h"
#include "testing/run_command.h"
#include "testing/scratch_dir.h"

namespace exo {
namespace {

using metrics::testing::WalkerSpec;
using metrics::testing::make_walker;

std::string format_exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/* the corrected gait's exoskeleton: 50 N·m (the limit) at the right hip for 1 s <= t < 2 s, else 10 N·m; 0 at the
 * other joints */
void add_exo_torque(Trajectory& t) {
  t.exo_torque = make_block("N*m", {"hip_flexion_r", "knee_angle_r", "hip_flexion_l", "knee_angle_l"}, t.samples());
  for (Eigen::Index k = 0; k < t.samples(); ++k) t.exo_torque.values(k, 0) = t.time[k] >= 1 && t.time[k] < 2 ? 50 : 10;
}

/* the share of samples at the limit that add_exo_torque gives an episode of `duration`, from `skip` s on */
double limit_share(double duration, double skip) {
  WalkerSpec s;
  s.duration = duration;
  const Trajectory t = make_walker(s);
  int kept = 0, at = 0;
  for (Eigen::Index k = 0; k < t.samples(); ++k)
    if (t.time[k] >= skip) ++kept, at += t.time[k] >= 1 && t.time[k] < 2;
  return static_cast<double>(at) / kept;
}

void write_rollouts(const std::string& path, double corrected_knee, bool with_falls = false) {
  io::H5Writer w(path);
  io::Provenance p;
  p.stage = "synthetic";
  w.set_provenance(p);
  const std::pair<const char*, double> conditions[] = {
      {"healthy", 0.6}, {"pathological", 0.3}, {"corrected", corrected_knee}};
  for (const auto& [name, knee] : conditions) {
    std::vector<Trajectory> eps;
    for (int i = 0; i < 3; ++i) {
      WalkerSpec s;
      s.duration = 4.0;
      s.knee_amp = knee;
      s.speed = 1.2 + 0.01 * i;
      s.body_mass = 74.5314;
      /* with_falls: healthy episode 1 falls at 3 s, pathological episode 2 at 1.5 s (truncated, fell = true) */
      const std::string c = name;
      const bool falls = with_falls && ((c == "healthy" && i == 1) || (c == "pathological" && i == 2));
      if (falls) s.duration = c == "healthy" ? 3.0 : 1.5;
      Trajectory t = make_walker(s);
      if (c == "corrected") add_exo_torque(t);
      t.seed = i;
      t.fell = falls;
      t.duration = s.duration;
      eps.push_back(t);
    }
    io::write_trajectories(w, eps, std::string("/") + name);
  }
  w.set_attribute("/", "duration", 4.0);
  w.commit();
}

class ReportStage : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ofstream(dir_.file("pipeline.yaml"))
        << "seed: 3\n"
           "stages:\n"
           "  metrics: {cmd: exo-metrics, config: [model, metrics], inputs: [rollouts.h5],\n"
           "            outputs: [metrics.h5, metrics.json]}\n"
           "  render: {cmd: exo-render, config: [model, render], inputs: [rollouts.h5],\n"
           "           outputs: [figure1.png, figure2.png, figure2.svg]}\n"
           "  report: {cmd: exo-report, config: [report],\n"
           "           inputs: [metrics/metrics.json, render/figure1.png, render/figure2.png],\n"
           "           outputs: [index.html, report.md, report.h5, metrics.json]}\n"
           "model: {file: " << EXO_SOURCE_DIR << "/data/models/h0914v3.yaml}\n"
           "input_dirs: [" << EXO_SOURCE_DIR << "/data]\n"
           "metrics: {skip_initial: 0.5, table_alignment: gait_cycle}\n"
           "render: {skip_initial: 0.5, frames: 4}\n"
           "report: {title: synthetic report}\n";
    write_rollouts(dir_.file("rollouts.h5"), 0.55);
  }
  exo::testing::CommandResult run(const std::string& args = "") {
    return exo::testing::run_command("cd " + dir_.path().string() + " && " + exo::testing::bin("exo-pipeline") +
                                     " run --config pipeline.yaml " + args);
  }
  exo::testing::ScratchDir dir_;
};

TEST_F(ReportStage, MetricsAndReportEndToEnd) {
  auto r = run();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Node m = io::load_yaml_file(dir_.file("data/runs/paper/metrics/metrics.json"));
  for (const char* a : {"time", "gait_cycle", "dtw"}) {
    const Node& c = *m.find_path(std::string("comparison.") + a);
    const double healthy = c.find_path("healthy.mse.mean")->as_double();
    const double patho = c.find_path("pathological.mse.mean")->as_double();
    const double corrected = c.find_path("corrected.mse.mean")->as_double();
    EXPECT_LT(corrected, patho) << a;
    EXPECT_LE(healthy, corrected) << a;
    EXPECT_EQ(c.find_path("pathological.mse.n")->as_int(), 3) << a;
  }
  EXPECT_NEAR(m.find_path("gait.healthy.walking_speed.mean")->as_double(), 1.21, 0.02);

  /* Table 2 for every condition: the exoskeleton's figures (none in healthy and pathological), the gait measures
   * it reuses, and the per-feature breakdown */
  EXPECT_EQ(m.find_path("table2.torque_limit")->as_double(), 50.0) << "model.simulation.exo_torque_limit";
  for (const char* c : {"healthy", "pathological", "corrected"}) {
    const Node* t2 = m.find_path(std::string("table2.conditions.") + c);
    ASSERT_NE(t2, nullptr) << c;
    EXPECT_EQ(t2->find_path("metabolic_cost.n")->as_int(), 3) << c;
    EXPECT_EQ(t2->find_path("cost_of_transport.mean")->as_double(),
              m.find_path(std::string("gait.") + c + ".cost_of_transport.mean")->as_double())
        << c;
    EXPECT_EQ(t2->find_path("stride_time.mean")->as_double(),
              m.find_path(std::string("gait.") + c + ".stride_time.mean")->as_double())
        << c;
    EXPECT_GT(t2->find_path("rmse_knee.n")->as_int(), 0) << c;
    const double share = t2->find_path("exo_hip_flexion_r_limit_fraction.mean")->as_double();
    const double peak = t2->find_path("exo_hip_flexion_r_peak_abs_torque.mean")->as_double();
    if (std::string(c) == "corrected") {
      EXPECT_NEAR(share, limit_share(4.0, 0.5), 1e-12);
      EXPECT_EQ(peak, 50.0);
      EXPECT_NE(t2->find_path("exo_hip_flexion_r_positive_work.mean")->as_double(), 0.0);
    } else {
      EXPECT_EQ(share, 0.0) << c;
      EXPECT_EQ(peak, 0.0) << c;
    }
    EXPECT_EQ(t2->find_path("exo_knee_angle_l_peak_abs_torque.mean")->as_double(), 0.0) << c;
    const Node* b = m.find_path(std::string("feature_breakdown.gait_cycle.") + c);
    ASSERT_NE(b, nullptr) << c;
    EXPECT_NE(b->find("mse_q_knee_angle_r"), nullptr);
    EXPECT_NE(b->find("standardised_mse_qdot_knee_angle_r"), nullptr);
  }
  /* the knee amplitude is what changed: the knee RMSE orders the conditions as Table 1 does */
  const double knee_patho = m.find_path("table2.conditions.pathological.rmse_knee.mean")->as_double();
  const double knee_corrected = m.find_path("table2.conditions.corrected.rmse_knee.mean")->as_double();
  EXPECT_LT(knee_corrected, knee_patho);
  EXPECT_GT(m.find_path("feature_breakdown.gait_cycle.pathological.mse_q_knee_angle_r.mean")->as_double(),
            m.find_path("feature_breakdown.gait_cycle.pathological.mse_q_hip_flexion_r.mean")->as_double());

  const std::string html = io::read_file(dir_.file("reports/paper/index.html"));
  EXPECT_NE(html.find("synthetic report"), std::string::npos);
  EXPECT_NE(html.find("1.09 ± 0.012"), std::string::npos) << "paper values beside ours";
  EXPECT_NE(html.find("change patho → corrected"), std::string::npos);
  const std::size_t table1_at = html.find("<h2>Table 1</h2>"), table2_at = html.find("<h2>Table 2");
  ASSERT_NE(table2_at, std::string::npos) << "Table 2 in the report";
  EXPECT_LT(table1_at, table2_at) << "after Table 1";
  EXPECT_LT(table2_at, html.find("<h2>All alignments")) << "before the other sections";
  EXPECT_NE(html.find("exo hip_flexion_r: share of samples at the torque limit"), std::string::npos);
  EXPECT_NE(html.find("gait-cycle RMSE vs healthy: knee [deg]"), std::string::npos);
  EXPECT_NE(html.find("Which features carry the change (gait_cycle alignment)"), std::string::npos);
  const std::string md = io::read_file(dir_.file("reports/paper/report.md"));
  EXPECT_NE(md.find("## Table 2: what the exoskeleton does for the patient"), std::string::npos);
  EXPECT_LT(md.find("## Table 1"), md.find("## Table 2"));
  EXPECT_NE(md.find("| peak knee flexion in swing [deg] |"), std::string::npos);
  for (const char* external : {"http://", "https://", "<link", "<script", "src=\"/", "src=\"file:", "@import"}) {
    EXPECT_EQ(html.find(external), std::string::npos) << "external reference " << external;
  }
  EXPECT_EQ(html.find("STALE"), std::string::npos);
  EXPECT_NE(html.find("src=\"data:image/png;base64,iVBORw0KGgo"), std::string::npos) << "figures inlined";
  EXPECT_TRUE(io::file_exists(dir_.file("reports/paper/report.md")));
  EXPECT_TRUE(io::file_exists(dir_.file("reports/paper/figure2.png"))) << "report.md's figures beside it";
  EXPECT_TRUE(io::file_exists(dir_.file("reports/paper/metrics.json")));

  /* report.h5 holds Table 1 equal to metrics.json, and opens in h5py */
  const double patho_mse = m.find_path("comparison.gait_cycle.pathological.mse.mean")->as_double();
  io::H5Reader h5(dir_.file("reports/paper/report.h5"));
  EXPECT_DOUBLE_EQ(h5.read_double_attribute("/table1/pathological/mse", "mean"), patho_mse);
  EXPECT_DOUBLE_EQ(h5.read_double_attribute("/table1/corrected/dissimilarity", "paper_mean"), 6.89);
  EXPECT_EQ(h5.read_matrix("/metrics/comparison/time/corrected/mse").rows, 3u);
  EXPECT_EQ(h5.read_matrix("/metrics/table2/conditions/corrected/exo_hip_flexion_r_limit_fraction").rows, 3u);
  EXPECT_EQ(h5.read_matrix("/metrics/feature_breakdown/gait_cycle/healthy/mse_q_knee_angle_r").rows, 3u);
  EXPECT_EQ(h5.read_bytes("/figures/figure1").substr(1, 3), "PNG");
  if (std::system("/usr/bin/python3 -c 'import h5py' 2>/dev/null") == 0) {
    const std::string py = dir_.file("check.py");
    std::ofstream(py) << "import sys, h5py\nf = h5py.File(sys.argv[1], 'r')\n"
                         "t = f['table1/pathological/mse']\n"
                         "assert abs(t.attrs['mean'] - float(sys.argv[2])) < 1e-12\n"
                         "assert f['metrics/comparison/dtw/healthy/mse'].shape == (3,)\n"
                         "assert isinstance(f.attrs['config_yaml'], str)\n";
    EXPECT_EQ(std::system(("/usr/bin/python3 " + py + " " + dir_.file("reports/paper/report.h5") + " " +
                           format_exact(patho_mse))
                              .c_str()),
              0);
  }
}

/* exo-report checks what it reads before rendering it: a metrics.json that is JSON but not exo-metrics' (a list, a
   map without its sections), or not JSON, and figures whose bytes are not the image their name says, are input
   errors naming the file; nothing is published. */
TEST_F(ReportStage, ReportRefusesInputsThatAreNotWhatTheySayTheyAre) {
  ASSERT_EQ(run().exit_code, 0);
  const std::string metrics = dir_.file("data/runs/paper/metrics/metrics.json");
  const std::string figure = dir_.file("data/runs/paper/render/figure1.png");
  const std::string good_metrics = io::read_file(metrics), good_figure = io::read_file(figure);
  const std::string report = "cd " + dir_.path().string() + " && " + exo::testing::bin("exo-report") +
                             " --config pipeline.yaml";
  std::filesystem::remove_all(dir_.path() / "reports");
  const std::pair<std::string, std::string> bad_metrics[] = {
      {"[1,2,3]", "expected exo-metrics' metrics (a map), got a sequence"},
      {"{\"comparison\": {}}", "missing key"},
      {"{\"table_alignment\": \"time\", \"comparison\": {\"time\": [1]}, \"falls\": {}, \"gait\": {}}",
       "comparison.time: expected a map, got a sequence"},
      {"table_alignment: time\n", "not valid JSON"},
  };
  for (const auto& [text, message] : bad_metrics) {
    std::ofstream(metrics) << text;
    const auto r = exo::testing::run_command(report);
    EXPECT_EQ(r.exit_code, 2) << text << ": " << r.output;
    EXPECT_NE(r.output.find("metrics.json"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << text << ": " << r.output;
  }
  std::ofstream(metrics) << good_metrics;
  std::ofstream(figure) << "GIF89a not a png";
  auto r = exo::testing::run_command(report);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("figure1.png: not a PNG file"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir_.path() / "reports/paper/index.html")) << "nothing published";
  std::ofstream(figure) << good_figure;
  r = exo::testing::run_command(report);
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST_F(ReportStage, ReportIsMarkedStaleWhenItsInputsChange) {
  ASSERT_EQ(run().exit_code, 0);
  /* new rollouts; only the metrics stage reruns (--only), so the published report is now older than its inputs */
  write_rollouts(dir_.file("rollouts.h5"), 0.5);
  auto r = run("--only metrics");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string html = io::read_file(dir_.file("reports/paper/index.html"));
  EXPECT_NE(html.find("STALE"), std::string::npos) << html.substr(0, 2000);
  EXPECT_NE(html.find("report: input data/runs/paper/metrics/metrics.json changed"), std::string::npos);
  EXPECT_TRUE(io::file_exists(dir_.file("reports/paper/STALE.txt")));
  /* bringing it up to date removes the mark */
  ASSERT_EQ(run().exit_code, 0);
  EXPECT_EQ(io::read_file(dir_.file("reports/paper/index.html")).find("STALE"), std::string::npos);
  EXPECT_FALSE(io::file_exists(dir_.file("reports/paper/STALE.txt")));
}

/* A published report (reports/<profile>/published.lock beside it) is checked by `exo-pipeline status` without the
   run folder, as in a fresh clone: a config change, a changed committed input and another executable make it say
   STALE, naming the stage and the reason; undoing the change makes it current again. status is read-only: the
   published pages are never marked and no STALE.txt appears. */
TEST_F(ReportStage, PublishedReportIsMarkedStaleWhenConfigInputsOrCodeChange) {
  auto r = run();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string lock = dir_.file("reports/paper/published.lock");
  ASSERT_TRUE(io::file_exists(lock)) << r.output;
  std::filesystem::remove_all(dir_.path() / "data/runs");  // a fresh clone has the reports, not the run folder
  const std::string page = dir_.file("reports/paper/index.html"), md = dir_.file("reports/paper/report.md");
  const std::string clean_page = io::read_file(page), clean_md = io::read_file(md);
  auto status = [&] {
    return exo::testing::run_command("cd " + dir_.path().string() + " && " + exo::testing::bin("exo-pipeline") +
                                     " status --config pipeline.yaml");
  };
  auto expect_current = [&](const char* what) {
    const auto s = status();
    EXPECT_EQ(s.exit_code, 0) << s.output;
    EXPECT_NE(s.output.find("published report reports/paper: current"), std::string::npos) << what << s.output;
    EXPECT_EQ(io::read_file(page), clean_page) << what;
    EXPECT_EQ(io::read_file(md), clean_md) << what;
    EXPECT_FALSE(io::file_exists(dir_.file("reports/paper/STALE.txt"))) << what;
  };
  auto expect_stale = [&](const std::string& reason) {
    const auto s = status();
    EXPECT_EQ(s.exit_code, 0) << s.output;
    EXPECT_NE(s.output.find("published report reports/paper: STALE"), std::string::npos) << s.output;
    EXPECT_NE(s.output.find(reason), std::string::npos) << s.output;
    EXPECT_EQ(io::read_file(page), clean_page) << reason << ": status marked the published page";
    EXPECT_EQ(io::read_file(md), clean_md) << reason << ": status marked the published Markdown";
    EXPECT_FALSE(io::file_exists(dir_.file("reports/paper/STALE.txt"))) << reason;
  };
  expect_current("as published");

  const std::string yaml = io::read_file(dir_.file("pipeline.yaml"));
  std::string changed = yaml;
  changed.replace(changed.find("frames: 4"), 9, "frames: 5");
  std::ofstream(dir_.file("pipeline.yaml")) << changed;
  expect_stale("render: config render.frames changed");
  /* the report reads the render stage's figures: it is stale after it */
  EXPECT_NE(status().output.find("report: after render"), std::string::npos);
  std::ofstream(dir_.file("pipeline.yaml")) << yaml;
  expect_current("config restored");

  const std::string rollouts = io::read_file(dir_.file("rollouts.h5"));
  write_rollouts(dir_.file("rollouts.h5"), 0.5);
  expect_stale("metrics: input rollouts.h5 changed");
  std::ofstream(dir_.file("rollouts.h5"), std::ios::binary) << rollouts;
  expect_current("input restored");

  /* an executable other than the one recorded: the record says another build made the report */
  const std::string record = io::read_file(lock);
  const Node rec = io::load_json_file(lock);
  const std::string exe = rec.find_path("stages.metrics.exe")->as_string();
  std::string other = record;
  other.replace(other.find(exe), exe.size(), std::string(exe.size(), '0'));
  std::ofstream(lock) << other;
  expect_stale("metrics: executable exo-metrics changed");
  std::ofstream(lock) << record;
  expect_current("record restored");

  /* a published data file that is not the recorded output */
  std::ofstream(dir_.file("reports/paper/metrics.json"), std::ios::app) << " ";
  expect_stale("report: published metrics.json is not the recorded output");
}

TEST_F(ReportStage, FallsAreCountedAndAHealthyFallIsReportedLoudly) {
  write_rollouts(dir_.file("rollouts.h5"), 0.55, true);
  auto r = run();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("healthy rollouts FELL"), std::string::npos) << r.output;
  const Node m = io::load_yaml_file(dir_.file("data/runs/paper/metrics/metrics.json"));
  EXPECT_EQ(m.find_path("falls.pathological.falls")->as_int(), 1);
  EXPECT_EQ(m.find_path("falls.healthy.falls")->as_int(), 1);
  EXPECT_EQ(m.find_path("falls.corrected.falls")->as_int(), 0);
  EXPECT_EQ(m.find_path("reference.rollouts")->as_int(), 2);
  EXPECT_DOUBLE_EQ(m.find_path("window")->as_double(), 4.0);
  /* the fallen pathological rollout is compared (held to the window), not dropped, in every alignment */
  for (const char* a : {"time", "gait_cycle", "dtw"}) {
    EXPECT_EQ(m.find_path(std::string("comparison.") + a + ".pathological.mse.n")->as_int(), 3) << a;
    EXPECT_EQ(m.find_path(std::string("comparison.") + a + ".pathological.mse.missing")->as_int(), 0) << a;
  }
  const std::string md = io::read_file(dir_.file("reports/paper/report.md"));
  EXPECT_NE(md.find("| pathological | 1/3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("HEALTHY REFERENCE"), std::string::npos);
  EXPECT_NE(md.find("another cadence"), std::string::npos) << "the cadence sentence beside Table 1";
  EXPECT_NE(io::read_file(dir_.file("reports/paper/index.html")).find("reference-warning"), std::string::npos);
}

TEST(Report, StudySummaryIsMeanAndSdOverSeedsWithFallsSummed) {
  auto metrics = [](double corrected_mse, int corrected_falls, double speed) {
    char buf[600];
    std::snprintf(buf, sizeof buf,
                  "{falls: {pathological: {falls: 2, rollouts: 10}, corrected: {falls: %d, rollouts: 10}},"
                  " gait: {corrected: {walking_speed: {mean: %g}, cadence: {mean: 100}}},"
                  " comparison: {time: {pathological: {mse: {mean: 1.0}}, corrected: {mse: {mean: %g}}},"
                  " gait_cycle: {corrected: {mse: {mean: 0.1}}}}}",
                  corrected_falls, speed, corrected_mse);
    return io::parse_yaml(buf, "m.json");
  };
  std::vector<report::StudyRun> runs;
  runs.push_back({"a1", {{"training.reward", "gail"}, {"training.seed", "1"}}, metrics(0.5, 0, 1.1)});
  runs.push_back({"a2", {{"training.reward", "gail"}, {"training.seed", "2"}}, metrics(0.7, 1, 1.3)});
  runs.push_back({"b1", {{"training.reward", "gail_task"}, {"training.seed", "1"}}, metrics(0.2, 3, 1.2)});
  const Node s = report::summarise_study(runs, "training.seed", 1);
  const auto& configs = s.at("configurations").items();
  ASSERT_EQ(configs.size(), 2u);
  EXPECT_EQ(configs[0].at("name").as_string(), "training.reward=gail");
  EXPECT_EQ(configs[0].at("seeds").items().size(), 2u);
  const Node& c = *configs[0].find_path("conditions.corrected");
  EXPECT_DOUBLE_EQ(c.find_path("time.mse.mean")->as_double(), 0.6);
  EXPECT_NEAR(c.find_path("time.mse.sd")->as_double(), 0.2 / std::sqrt(2.0), 1e-9);  // 10 digits in JSON
  EXPECT_EQ(c.find_path("time.mse.n")->as_int(), 2);
  EXPECT_EQ(c.at("falls").as_int(), 1);
  EXPECT_EQ(c.at("rollouts").as_int(), 20);
  EXPECT_DOUBLE_EQ(c.find_path("walking_speed.mean")->as_double(), 1.2);
  EXPECT_EQ(configs[0].find_path("conditions.pathological.falls")->as_int(), 4);
  EXPECT_EQ(configs[1].find_path("conditions.corrected.time.mse.sd")->as_double(), 0.0);  // one seed
  const std::string md = report::render_study_markdown(s, "t");
  EXPECT_NE(md.find("| corrected | 1/20 | 0.6 ± 0.14 |"), std::string::npos) << md;
  EXPECT_NE(md.find("0.96 ± 0.001"), std::string::npos) << "the paper's values beside ours";
}

TEST(Report, Table1AndRelativeChange) {
  const Node m = io::parse_yaml(
      "{table_alignment: time, comparison: {time: {pathological: {mse: {mean: 2, sd: 0.1, n: 10}},"
      " corrected: {mse: {mean: 1.5, sd: 0.2, n: 10}}}}}",
      "m.json");
  const auto rows = report::make_table1(m);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_DOUBLE_EQ(rows[0].ours[0].mean, 2);
  EXPECT_DOUBLE_EQ(rows[1].ours[0].sd, 0.2);
  EXPECT_TRUE(std::isnan(rows[1].ours[2].mean)) << "missing metrics stay NaN";
  EXPECT_DOUBLE_EQ(report::relative_change(2, 1.5), -25);
  EXPECT_DOUBLE_EQ(rows[0].paper[2].mean, 14.33);
  EXPECT_EQ(report::format_summary({1.09, 0.012, 10}), "1.09 ± 0.012");
  EXPECT_EQ(report::html_escape("<a & \"b\">"), "&lt;a &amp; &quot;b&quot;&gt;");
}

/* The render stage draws sweep.png from a sweep.json input and the report stage adds the sweep section and the
   figure; a disabled sweep gives the section's reason and no figure. */
TEST_F(ReportStage, SweepFigureAndSectionEndToEnd) {
  std::ofstream(dir_.file("pipeline.yaml"))
      << "seed: 3\n"
         "stages:\n"
         "  metrics: {cmd: exo-metrics, config: [model, metrics], inputs: [rollouts.h5],\n"
         "            outputs: [metrics.h5, metrics.json]}\n"
         "  render: {cmd: exo-render, config: [model, render], inputs: [rollouts.h5, sweep.json],\n"
         "           outputs: [figure2.png, sweep.png, sweep.svg]}\n"
         "  report: {cmd: exo-report, config: [report],\n"
         "           inputs: [metrics/metrics.json, render/figure2.png, render/sweep.png, sweep.json],\n"
         "           outputs: [index.html, report.md, report.h5, metrics.json]}\n"
         "model: {file: " << EXO_SOURCE_DIR << "/data/models/h0914v3.yaml}\n"
         "input_dirs: [" << EXO_SOURCE_DIR << "/data]\n"
         "metrics: {skip_initial: 0.5}\n"
         "render: {skip_initial: 0.5, frames: 4}\n"
         "report: {title: synthetic report}\n";
  const std::string stat = R"({"mean": 1.0, "sd": 0.1, "n": 1})";
  const auto point = [&](const char* label, int rank, const char* weights, double diss) {
    return std::string("{\"label\": \"") + label + "\", \"rank\": " + std::to_string(rank) + ", \"weights\": " +
           weights + ", \"dissimilarity\": {\"mean\": " + std::to_string(diss) + ", \"sd\": null, \"n\": 1}, " +
           "\"mse\": " + stat + ", \"mae\": " + stat + ", \"speed\": " + stat +
           ", \"falls\": {\"total\": 1, \"rollouts\": 10}, \"seeds\": [{\"seed\": 1, \"dissimilarity\": " +
           std::to_string(diss) + "}]}";
  };
  std::ofstream(dir_.file("sweep.json"))
      << R"({"enabled": true, "alignment": "time", "selection": "lowest mean validation dissimilarity",
  "total_steps": 2000, "seeds": [1], "validation": {"episodes": 2, "duration": 4},
  "reference": {"pathological": {"dissimilarity": {"mean": 14.3, "sd": 0.2}, "mse": {"mean": 1.1, "sd": 0.01},
    "mae": {"mean": 2.1, "sd": 0.01}, "falls": 0, "rollouts": 10, "speed": 1.1}},
  "points": [)" << point("p01", 2, R"({"velocity": 0, "grf": 0, "limit": 0, "disc": 10})", 9.5) << ", "
      << point("p02", 1, R"({"velocity": 10, "grf": -3, "limit": 0, "disc": 10})", 8.25) << R"(],
  "selected": {"label": "p02", "weights": {"velocity": 10, "grf": -3, "limit": 0, "disc": 10}},
  "paper": {"weights": {"velocity": 10, "grf": -3, "limit": -0.1, "disc": 10}, "label": null},
  "timing": {"wall_s": 1.5, "ranks": 1, "jobs_run": 2, "jobs_reused": 0}})";
  auto r = run();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(io::read_file(dir_.file("data/runs/paper/render/sweep.png")).substr(1, 3), "PNG");
  EXPECT_NE(io::read_file(dir_.file("data/runs/paper/render/sweep.svg")).find("<svg"), std::string::npos);
  const std::string html = io::read_file(dir_.file("reports/paper/index.html"));
  EXPECT_NE(html.find("<h2>Reward-weight sweep</h2>"), std::string::npos);
  EXPECT_NE(html.find("<td>1</td><td>p02 (selected)</td>"), std::string::npos) << html.substr(0, 4000);
  EXPECT_NE(html.find("<img alt=\"sweep\" src=\"data:image/png;base64,"), std::string::npos);
  EXPECT_NE(io::read_file(dir_.file("reports/paper/report.md")).find("![sweep](<sweep.png>)"), std::string::npos);
  EXPECT_TRUE(io::file_exists(dir_.file("reports/paper/sweep.png")));
  {
    io::H5Reader h5(dir_.file("reports/paper/report.h5"));
    EXPECT_DOUBLE_EQ(h5.read_double_attribute("/sweep/points/p02/dissimilarity", "mean"), 8.25);
    EXPECT_EQ(h5.read_string_attribute("/sweep", "selection"), "lowest mean validation dissimilarity");
    EXPECT_EQ(h5.read_bytes("/figures/sweep").substr(1, 3), "PNG");
  }

  /* a disabled sweep: the reason, no table, no figure (the render stage's sweep.png only says no sweep ran) */
  std::ofstream(dir_.file("sweep.json"))
      << R"({"enabled": false, "reason": "sweep.enabled is false in this profile"})";
  r = run();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(io::read_file(dir_.file("data/runs/paper/render/sweep.png")).substr(1, 3), "PNG");
  const std::string off = io::read_file(dir_.file("reports/paper/index.html"));
  EXPECT_NE(off.find("No reward-weight sweep was run: sweep.enabled is false in this profile"), std::string::npos);
  EXPECT_EQ(off.find("alt=\"sweep\""), std::string::npos);
  EXPECT_FALSE(io::H5Reader(dir_.file("reports/paper/report.h5")).exists("/figures/sweep"));

  /* a sweep.json of the wrong shape stops the render stage naming the key */
  std::ofstream(dir_.file("sweep.json")) << R"({"enabled": true, "alignment": "time"})";
  r = exo::testing::run_command("cd " + dir_.path().string() + " && " + exo::testing::bin("exo-render") +
                                " --config pipeline.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("selection: missing key"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace exo
