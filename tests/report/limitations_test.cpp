// The Limitations section says only what its inputs hold: the seed count, the phase share computed from a synthetic
// metrics tree (expected values by hand), a departure from the paper only where the training departs, and what
// metrics.json lacks.
#include "report/limitations.h"

#include <gtest/gtest.h>

#include <cmath>

#include "io/yaml.h"
#include "report/report.h"

namespace exo::report {
namespace {

/* time MSE 1 → 0.5, gait-cycle MSE 0.25 → 0.125 (every number exact in binary) */
Node synthetic_metrics() {
  return io::parse_yaml(
      "{table_alignment: time, skip_initial: 2, window: 10,"
      " comparison: {time: {pathological: {mse: {mean: 1.0}}, corrected: {mse: {mean: 0.5}}},"
      "              gait_cycle: {pathological: {mse: {mean: 0.25}}, corrected: {mse: {mean: 0.125}}}}}",
      "metrics.json");
}

/* the paper's settings: nothing departs */
TrainingFacts paper_training() {
  TrainingFacts t;
  t.source = "the test";
  t.n_steps = t.reference_n_steps = 2048;
  t.envs = 8;
  t.epochs = t.reference_epochs = 10;
  t.discriminator = true;
  t.discriminator_input = t.reference_discriminator_input = "state";
  return t;
}

std::string all_text(const std::vector<LimitationItem>& items) {
  std::string s;
  for (const LimitationItem& i : items) s += i.text + "\n";
  return s;
}

TEST(Limitations, NameTheSeedCount) {
  RunFacts facts;
  facts.training = paper_training();
  facts.training->training_seed = 3;
  const std::vector<LimitationItem> items = limitation_items(synthetic_metrics(), facts);
  ASSERT_FALSE(items.empty());
  EXPECT_EQ(items[0].text.rfind("Training seeds: 1 (training.seed 3).", 0), 0u) << items[0].text;
  EXPECT_EQ(limitation_items(synthetic_metrics(), {})[0].text.rfind("Training seeds: 1. ", 0), 0u);
}

TEST(Limitations, StudySummaryNamesEachConfigurationsSeeds) {
  const Node summary = io::parse_yaml(
      "{seed_key: training.seed, configurations: [{name: training.reward=gail, seeds: ['1', '2']},"
      " {name: training.reward=task_only, seeds: ['1']}]}",
      "study.json");
  const std::vector<LimitationItem> items = study_limitation_items(summary);
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].text, "Training seeds of training.reward=gail: 2 (training.seed 1, 2).");
  EXPECT_EQ(items[1].text, "Training seeds of training.reward=task_only: 1 (training.seed 1).");
}

TEST(Limitations, TimeMinusGaitCycleFiguresAreTheRunsOwn) {
  const PhaseShare p = phase_share(synthetic_metrics());
  EXPECT_DOUBLE_EQ(p.gap_pathological(), 0.75);  // 1 − 0.25
  EXPECT_DOUBLE_EQ(p.gap_corrected(), 0.375);    // 0.5 − 0.125
  EXPECT_DOUBLE_EQ(p.reduction(), 0.5);          // 1 − 0.5
  EXPECT_DOUBLE_EQ(p.share(), 0.75);             // (0.75 − 0.375) / 0.5
  const std::string text = all_text(limitation_items(synthetic_metrics(), {}));
  EXPECT_NE(text.find("0.75 for the pathological gait (1 − 0.25) and 0.375 for the corrected one (0.5 − 0.125)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("reduction, 0.5, the fall of this difference accounts for 0.375 (75 %)"), std::string::npos)
      << text;
  /* no reduction: no share, said so */
  const Node worse = io::parse_yaml(
      "{comparison: {time: {pathological: {mse: {mean: 1.0}}, corrected: {mse: {mean: 1.5}}},"
      " gait_cycle: {pathological: {mse: {mean: 0.25}}, corrected: {mse: {mean: 0.5}}}}}",
      "metrics.json");
  EXPECT_TRUE(std::isnan(phase_share(worse).share()));
  EXPECT_NE(all_text(limitation_items(worse, {})).find("did not fall"), std::string::npos);
  /* a missing value: not computed, and the key it needs named */
  const Node none = io::parse_yaml("{comparison: {time: {}}}", "metrics.json");
  EXPECT_NE(all_text(limitation_items(none, {})).find("not computed"), std::string::npos);
}

TEST(Limitations, ADepartureIsListedOnlyWhenTheTrainingDeparts) {
  EXPECT_TRUE(training_departures(paper_training()).empty());
  RunFacts facts;
  facts.training = paper_training();
  EXPECT_NE(all_text(limitation_items(synthetic_metrics(), facts)).find("departs from none"), std::string::npos);

  TrainingFacts rollout = paper_training();
  rollout.n_steps = 1024;
  rollout.epochs = 5;
  auto d = training_departures(rollout);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NE(d[0].text.find("1024 steps × 8 environments with 5 epochs"), std::string::npos) << d[0].text;
  EXPECT_NE(d[0].text.find("2048 steps and 10 epochs"), std::string::npos) << d[0].text;
  EXPECT_EQ(d[0].doc.rfind("docs/training.md#ppo-settings", 0), 0u);

  TrainingFacts normalised = paper_training();
  normalised.normalize_rewards = true;
  d = training_departures(normalised);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NE(d[0].text.find("normalised"), std::string::npos);
  EXPECT_EQ(d[0].doc, "docs/training.md#gail-details-that-change-results");

  TrainingFacts next_state = paper_training();
  next_state.discriminator_input = "next_state";
  d = training_departures(next_state);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NE(d[0].text.find("D(s′)"), std::string::npos);
  EXPECT_NE(d[0].text.find("D(s), the observation before the action"), std::string::npos);
  /* without a discriminator its input is no departure */
  next_state.discriminator = false;
  EXPECT_TRUE(training_departures(next_state).empty());
}

TEST(Limitations, WhatWasNotMeasuredComesFromTheRun) {
  RunFacts facts;
  facts.model = ModelFacts{"H0914v3", {"pelvis_tilt", "pelvis_tx", "pelvis_ty"}, true};
  const std::string text = all_text(limitation_items(synthetic_metrics(), facts));
  /* no condition has a comparison at the table's alignment in the synthetic tree but the two above */
  EXPECT_EQ(text.find("the condition pathological"), std::string::npos) << text;
  EXPECT_NE(text.find("the condition healthy"), std::string::npos) << text;
  EXPECT_NE(text.find("metrics.json has no robustness"), std::string::npos) << text;
  EXPECT_NE(text.find("metrics.json has no table2"), std::string::npos) << text;
  EXPECT_NE(text.find("t = 2 … 10 s"), std::string::npos) << text;
  EXPECT_NE(text.find("3 degrees of freedom (pelvis_tilt, pelvis_tx, pelvis_ty)"), std::string::npos) << text;
  facts.model->planar = false;
  EXPECT_EQ(all_text(limitation_items(synthetic_metrics(), facts)).find("sagittal"), std::string::npos);
}

TEST(Limitations, TheReportEndsWithTheSectionAndLinksItsDocuments) {
  ReportInputs in;
  in.metrics = synthetic_metrics();
  in.facts.training = paper_training();
  in.facts.training->normalize_rewards = true;
  in.facts.docs_root = "../../";
  const std::string md = render_markdown(in), html = render_html(in);
  const std::size_t section = md.find("\n## Limitations\n");
  ASSERT_NE(section, std::string::npos) << md;
  EXPECT_LT(md.find("## Figures"), section);
  EXPECT_NE(md.find("](<../../docs/training.md#gail-details-that-change-results>)"), std::string::npos) << md;
  EXPECT_NE(html.find("<a href=\"../../docs/training.md#gail-details-that-change-results\">"), std::string::npos);
  /* not inside the repository: the document is named, not linked */
  const std::vector<LimitationItem> items = training_departures(*in.facts.training);
  EXPECT_EQ(limitations_html(items, "").find("<a "), std::string::npos);
  EXPECT_NE(limitations_html(items, "").find("docs/training.md#gail-details-that-change-results"), std::string::npos);
}

}  // namespace
}  // namespace exo::report
