// One config idiom: every options struct declares its fields once (core/fields.h); its reader rejects unknown keys
// naming them, its key set equals the key set of its schema rule in pipeline.yaml's schema, the rule built from the
// declaration equals pipeline's hand-written one, and no config key is looked up by its spelling elsewhere in src/.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <type_traits>

#include "core/error.h"
#include "core/field_io.h"
#include "io/json.h"
#include "io/yaml.h"
#include "pipeline/schema.h"
#include "rl/config.h"
#include "study/comparison.h"
#include "study/config_rules.h"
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
  pipeline::install_section_rules(config_section_rules());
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

/* ---- the schema of each section, built from the declarations, is pipeline's hand-written one ---- */

/* The differences "<path>: <aspect>" between a built rule and the hand-written one */
void compare_rules(const std::string& path, const Rule& built, const Rule& hand, std::set<std::string>& diffs) {
  if (built.type != hand.type) diffs.insert(path + ": type");
  if (built.unit != hand.unit) diffs.insert(path + ": unit");
  if (built.min != hand.min || built.max != hand.max || built.min_exclusive != hand.min_exclusive)
    diffs.insert(path + ": range");
  if (built.allowed != hand.allowed) diffs.insert(path + ": allowed");
  if (built.required != hand.required) diffs.insert(path + ": required");
  if (built.doc.empty()) diffs.insert(path + ": doc");
  std::vector<std::string> bk, hk;
  for (const auto& [k, r] : built.children) bk.push_back(k);
  for (const auto& [k, r] : hand.children) hk.push_back(k);
  if (bk != hk) diffs.insert(path + ": keys");
  for (const auto& [k, r] : built.children)
    if (const Rule* h = hand.child(k); h && hand.type == Rule::Type::kMap) compare_rules(path + "." + k, r, *h, diffs);
  if (bool(built.element) != bool(hand.element))
    diffs.insert(path + ": element");
  else if (built.element)
    compare_rules(path + ".<name>", *built.element, *hand.element, diffs);
}

TEST(Options, TheSchemaHoldsTheRulesBuiltFromTheDeclarations) {
  /* installed as the loader installs them (app::load_options' sections hook): every built rule is the schema's at
     its path, a sub-path (model.simulation) inside its section, and a profile overrides the same keys */
  pipeline::install_section_rules(config_section_rules());
  const Rule* profile = pipeline::find_rule("profiles");
  ASSERT_TRUE(profile != nullptr && profile->element);
  for (const auto& [path, built] : config_section_rules()) {
    std::set<std::string> diffs;
    const Rule* in_schema = pipeline::find_rule(path);
    ASSERT_NE(in_schema, nullptr) << path;
    compare_rules(path, built, *in_schema, diffs);
    EXPECT_TRUE(diffs.empty()) << path << ": " << diffs.size() << " differences";
    const Rule* overridden = profile->element->child(path.substr(0, path.find('.')));
    ASSERT_NE(overridden, nullptr) << path;
  }
  EXPECT_NE(pipeline::find_rule("model.file"), nullptr); /* the section's own key, written in pipeline */
}

/* the writer's canonical form reads back to the same struct, for every section's defaults (which must lie in their
   declared ranges) */
template <class S>
void expect_round_trip(const char* what) {
  const S defaults{};
  const Node written = write_fields(defaults);
  S back{};
  EXPECT_NO_THROW(read_fields(written, back)) << what;
  EXPECT_EQ(io::to_json(write_fields(back), -1), io::to_json(written, -1)) << what;
  const std::size_t empty_optionals = std::is_same_v<S, TrainingConfig> ? 1 : 0;  // training.seed
  EXPECT_EQ(written.size(), field_keys(back).size() - empty_optionals) << what;
}

TEST(Options, TheWriterWritesEveryFieldAndReadsBack) {
  expect_round_trip<sim::SimOptions>("model.simulation");
  expect_round_trip<TrainingConfig>("training");  // its training.seed is empty: left out
  expect_round_trip<TuningConfig>("tuning.<run>");
  expect_round_trip<ExpertOptions>("expert.<run>");
  expect_round_trip<EvaluationOptions>("evaluation");
  expect_round_trip<MetricsOptions>("metrics");
  expect_round_trip<FigureOptions>("render");
  expect_round_trip<SweepOptions>("sweep");
  /* a value set on the struct is what the writer writes, exactly */
  TrainingConfig t;
  t.trainer.ppo.learning_rate = 0.1 + 0.2;
  t.training_seed = 3;
  const Node w = write_fields(t);
  EXPECT_EQ(w.find_path("trainer.ppo.learning_rate")->as_double(), 0.1 + 0.2);
  EXPECT_EQ(w.find_path("seed")->as_int(), 3);
}

/* ---- no config key is looked up by its spelling outside its declaration ---- */

/* every key an options struct declares, with the number of structs that declare it */
struct KeyCounter {
  std::map<std::string, int>* count;
  template <class T, class... A>
  void field(std::string_view key, T& v, std::string_view, const A&...) {
    ++(*count)[std::string(key)];
    if constexpr (Described<T>) {
      KeyCounter nested{count};
      v.describe(nested);
    }
  }
};

std::map<std::string, int> declared_keys() {
  std::map<std::string, int> count;
  KeyCounter c{&count};
  sim::SimOptions sim;
  TrainingConfig training;  // with rl::TrainerOptions and its parts, env::ExoEnvOptions
  TuningConfig tuning;
  ExpertOptions expert;
  EvaluationOptions evaluation;
  MetricsOptions metrics;
  FigureOptions render;
  SweepOptions sweep;
  sim.describe(c), training.describe(c), tuning.describe(c), expert.describe(c), evaluation.describe(c);
  metrics.describe(c), render.describe(c), sweep.describe(c);
  return count;
}

/* The string literals of a C++ source (comments skipped) that are the key argument of a Node lookup:
   .find("k"), .at("k"), .get_int("k", ...) and the other get_*, .find_path("k"), .erase("k"). */
std::vector<std::string> looked_up_literals(const std::string& text) {
  static const char* const kLookups[] = {".find(", "->find(", ".at(", "->at(", "get_double(", "get_int(",
                                         "get_bool(", "get_string(", "find_path(", ".erase(", "->erase("};
  std::vector<std::string> out;
  std::string code;  // the source so far without comments, literals and blanks
  for (std::size_t i = 0; i < text.size();) {
    if (text.compare(i, 2, "//") == 0) {
      i = std::min(text.find('\n', i), text.size());
    } else if (text.compare(i, 2, "/*") == 0) {
      i = std::min(text.find("*/", i + 2), text.size()) + 2;
    } else if (text[i] == '\'' && (i == 0 || !std::isalnum(static_cast<unsigned char>(text[i - 1])))) {
      for (++i; i < text.size() && text[i] != '\''; ++i)
        if (text[i] == '\\') ++i;
      ++i;
    } else if (text[i] == '"') {
      std::string lit;
      for (++i; i < text.size() && text[i] != '"'; ++i) {
        if (text[i] == '\\') lit += text[i++];
        lit += text[i];
      }
      ++i;
      for (const char* l : kLookups)
        if (code.size() >= std::strlen(l) && code.compare(code.size() - std::strlen(l), std::strlen(l), l) == 0)
          out.push_back(lit);
      code += "\"\"";
    } else {
      if (!std::isspace(static_cast<unsigned char>(text[i]))) code += text[i];
      ++i;
    }
  }
  return out;
}

TEST(Options, NoConfigKeyIsLookedUpByItsSpellingOutsideItsDeclaration) {
  /* Where a lookup by a declared key's spelling is not a lookup of that config key, by file: (file, key). */
  const std::set<std::pair<std::string, std::string>> other_formats = {
      /* other files that share a key's word: the model and its subjects (YAML), state blocks, metrics.json,
         sweep.json and selected.json, study summaries */
      {"src/model/model_spec.cpp", "contact"}, {"src/model/model_spec.cpp", "enabled"},
      {"src/model/model_spec.cpp", "muscles"}, {"src/model/subject.cpp", "muscles"},
      {"src/control/sensor_history.cpp", "frames"}, {"src/gait/walker.cpp", "gains"},
      {"src/report/report.cpp", "table_alignment"}, {"src/report/text.cpp", "table_alignment"},
      {"src/report/limitations.cpp", "seeds"}, {"src/report/study.cpp", "seed"},
      {"src/report/study.cpp", "seeds"}, {"src/report/sweep_section.cpp", "alignment"},
      {"src/report/sweep_section.cpp", "duration"}, {"src/report/sweep_section.cpp", "enabled"},
      {"src/report/sweep_section.cpp", "episodes"}, {"src/report/sweep_section.cpp", "points"},
      {"src/report/sweep_section.cpp", "seed"}, {"src/report/sweep_section.cpp", "seeds"},
      {"src/report/sweep_section.cpp", "selection"}, {"src/report/sweep_section.cpp", "total_steps"},
      {"src/report/sweep_section.cpp", "validation"}, {"src/study/figures.cpp", "alignment"},
      {"src/study/figures.cpp", "enabled"}, {"src/study/figures.cpp", "points"},
      {"src/study/figures.cpp", "seeds"}, {"src/study/sweep_options.cpp", "enabled"},
      /* config keys of sections no options struct declares yet: the root seed, `study` (grid, configurations'
         seeds) and `subjects` (muscles) */
      {"src/pipeline/config.cpp", "seed"}, {"src/pipeline/grid.cpp", "seed"}, {"src/pipeline/grid.cpp", "grid"},
      {"src/pipeline/grid.cpp", "seeds"}, {"src/study/subject.cpp", "muscles"},
      /* sweep.json: whether the sweep ran (the report leaves out a disabled sweep's figure) */
      {"src/app/report_stage.cpp", "enabled"},
      /* metrics.json's `robustness` (the robustness stage's robustness.json, which the report stage adds) */
      {"src/app/report_stage.cpp", "robustness"}, {"src/report/robustness.cpp", "robustness"},
  };

  const std::map<std::string, int> declared = declared_keys();
  const std::filesystem::path src = std::filesystem::path(EXO_SOURCE_DIR) / "src";
  std::set<std::pair<std::string, std::string>> found;
  for (const auto& e : std::filesystem::recursive_directory_iterator(src)) {
    const std::string rel = "src/" + std::filesystem::relative(e.path(), src).generic_string();
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file() || (ext != ".h" && ext != ".cpp")) continue;
    std::ifstream in(e.path());
    std::stringstream text;
    text << in.rdbuf();
    for (const std::string& lit : looked_up_literals(text.str()))
      if (declared.count(lit)) found.insert({rel, lit});
  }
  std::string unexpected, gone;
  for (const auto& f : found)
    if (!other_formats.count(f)) unexpected += "\n  " + f.first + ": \"" + f.second + "\"";
  for (const auto& f : other_formats)
    if (!found.count(f)) gone += "\n  " + f.first + ": \"" + f.second + "\"";
  EXPECT_TRUE(unexpected.empty()) << "config keys looked up by hand (use the struct the declaration reads):"
                                  << unexpected;
  EXPECT_TRUE(gone.empty()) << "no longer looked up: take them off the test's lists" << gone;
  int twice = 0;
  for (const auto& [key, n] : declared) twice += n > 1;
  std::printf("%zu declared keys (%d declared by more than one struct)\n", declared.size(), twice);
}

}  // namespace
}  // namespace exo::study
