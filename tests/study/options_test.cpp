// One config idiom: every options struct of the study layer holds its defaults once, its reader rejects unknown
// keys naming them, and its key set equals the key set of its schema rule in pipeline.yaml's schema.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <set>

#include "core/error.h"
#include "io/yaml.h"
#include "pipeline/schema.h"
#include "rl/config.h"
#include "study/comparison.h"
#include "study/evaluation.h"
#include "study/expert.h"
#include "study/figures.h"
#include "study/sweep.h"
#include "study/training.h"
#include "study/tuning.h"

namespace exo::study {
namespace {

/* the keys a schema rule admits (a map's children; for a map_of, its element's) */
std::set<std::string> schema_keys(const std::string& dotted) {
  const pipeline::Rule* r = pipeline::find_rule(dotted);
  EXPECT_NE(r, nullptr) << dotted;
  if (!r) return {};
  if (r->type == pipeline::Rule::Type::kMapOf) r = r->element.get();
  std::set<std::string> out;
  for (const auto& [k, child] : r->children) out.insert(k);
  return out;
}

std::set<std::string> as_set(const std::vector<std::string>& v) { return {v.begin(), v.end()}; }

TEST(Options, EveryReadersKeysAreItsSchemaRulesKeys) {
  EXPECT_EQ(as_set(expert_option_keys()), schema_keys("expert"));
  EXPECT_EQ(as_set(tuning_option_keys()), schema_keys("tuning"));
  EXPECT_EQ(as_set(evaluation_option_keys()), schema_keys("evaluation"));
  EXPECT_EQ(as_set(sweep_option_keys()), schema_keys("sweep"));
  EXPECT_EQ(as_set(metrics_option_keys()), schema_keys("metrics"));
  EXPECT_EQ(as_set(render_option_keys()), schema_keys("render"));
  EXPECT_EQ(as_set(training_option_keys()), schema_keys("training"));
  EXPECT_EQ(as_set(env::env_option_keys()), schema_keys("training.env"));
}

/* The keys a reader accepts, read back from its unknown-key error (check_keys lists them): works for every reader of
   the one idiom without exposing its list. `nest` puts the bogus key at that sub-path of the node passed in. */
std::set<std::string> accepted_keys(const std::function<void(const Node&)>& read, const std::string& nest) {
  Node root = io::parse_yaml(nest.empty() ? "bogus_key: 1\n" : nest + ": {bogus_key: 1}\n", "test.yaml");
  try {
    read(root);
  } catch (const InputError& e) {
    const std::string m = e.what(), tag = "expected one of: ";
    const std::size_t a = m.find(tag), b = m.find(')', a);
    EXPECT_NE(a, std::string::npos) << m;
    std::set<std::string> keys;
    std::string list = m.substr(a + tag.size(), b - a - tag.size());
    for (std::size_t p = 0; p <= list.size();) {
      const std::size_t q = std::min(list.find(", ", p), list.size());
      keys.insert(list.substr(p, q - p));
      p = q + 2;
    }
    return keys;
  }
  ADD_FAILURE() << "the reader accepted bogus_key";
  return {};
}

TEST(Options, TheTrainersReadersAcceptExactlyTheSchemasKeys) {
  const auto trainer = [](const Node& n) { (void)rl::make_trainer_options(n); };
  /* seed and reward_weights are set by study::make_training_config (training.seed, the named reward configuration),
     not by users: the schema leaves them out on purpose */
  std::set<std::string> top = schema_keys("training.trainer");
  top.insert("seed");
  top.insert("reward_weights");
  EXPECT_EQ(accepted_keys(trainer, ""), top);
  EXPECT_EQ(accepted_keys(trainer, "policy"), schema_keys("training.trainer.policy"));
  EXPECT_EQ(accepted_keys(trainer, "ppo"), schema_keys("training.trainer.ppo"));
  EXPECT_EQ(accepted_keys(trainer, "gail"), schema_keys("training.trainer.gail"));
  Node gail = io::parse_yaml("gail: {discriminator: {bogus_key: 1}}\n", "test.yaml");
  const auto disc = [&](const Node&) { (void)rl::make_trainer_options(gail); };
  EXPECT_EQ(accepted_keys(disc, ""), schema_keys("training.trainer.gail.discriminator"));
  /* and the study's own readers agree with their declared lists */
  EXPECT_EQ(accepted_keys([](const Node& n) { (void)make_metrics_options(n); }, ""), as_set(metrics_option_keys()));
}

/* a one-key section at `path` with an unknown key */
Node with_unknown_key(const std::string& path) {
  Node n = io::parse_yaml("bogus_key: 1\n", "test.yaml");
  n.reroot(path);
  return n;
}

template <class Read>
void expect_unknown_key_named(Read read, const std::string& path) {
  try {
    read(with_unknown_key(path));
    ADD_FAILURE() << path << ": expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ".bogus_key"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos) << e.what();
  }
}

TEST(Options, ReadersRejectUnknownKeysNamingThem) {
  expect_unknown_key_named([](const Node& n) { make_expert_options(n, "healthy"); }, "expert.healthy");
  expect_unknown_key_named([](const Node& n) { make_tuning_config(n, "healthy", 1); }, "tuning.healthy");
  expect_unknown_key_named([](const Node& n) { make_evaluation_options(n); }, "evaluation");
  expect_unknown_key_named([](const Node& n) { make_sweep_options(n); }, "sweep");
  expect_unknown_key_named([](const Node& n) { make_metrics_options(n); }, "metrics");
  expect_unknown_key_named(
      [](const Node& n) {
        FigureOptions o;
        read_render_options(n, o);
      },
      "render");
  expect_unknown_key_named([](const Node& n) { make_training_config(n, 1); }, "training");
}

TEST(Options, AnEmptySectionGivesTheStructsDefaults) {
  const Node empty = Node::make_map({}, "metrics");
  const MetricsOptions m = make_metrics_options(empty);
  EXPECT_EQ(m.skip_initial, MetricsOptions{}.skip_initial);
  EXPECT_EQ(m.skip_initial, kSkipInitial);
  EXPECT_EQ(m.dtw_band, MetricsOptions{}.dtw_band);
  const ExpertOptions e = make_expert_options(Node::make_map({}, "expert.healthy"), "healthy");
  EXPECT_EQ(e.subject, "healthy");
  EXPECT_EQ(e.episodes, ExpertOptions{}.episodes);
  EXPECT_EQ(e.require_no_fall, ExpertOptions{}.require_no_fall);
  const TuningConfig t = make_tuning_config(Node::make_map({}, "tuning.patient"), "patient", 3);
  EXPECT_EQ(t.subject, "patient");
  EXPECT_EQ(t.tune.relative_step, tune::TuneOptions{}.relative_step);
  EXPECT_EQ(t.tune.rollout.duration, tune::TuneOptions{}.rollout.duration);
  EXPECT_GE(t.tune.threads, 1);
  FigureOptions f;
  read_render_options(Node::make_map({}, "render"), f);
  EXPECT_EQ(f.skip_initial, kSkipInitial);
  /* a bad value names its key */
  try {
    make_metrics_options(io::parse_yaml("grf_normalisation: kilograms\n", "test.yaml"));
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grf_normalisation"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace exo::study
