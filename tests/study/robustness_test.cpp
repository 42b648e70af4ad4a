// The robustness walks: a push scheduled on the policy period's grid within its range and mirrored backward; the
// options' consistency; and a small run whose tree keeps every rollout of every condition (falls counted, never
// dropped) per block and per push direction.
#include "study/robustness.h"

#include <gtest/gtest.h>

#include <cmath>

#include "io/yaml.h"

namespace exo::study {
namespace {

const std::string kSource = EXO_SOURCE_DIR;

TEST(Robustness, APushIsScheduledOnThePolicyGridWithinItsRangeAndMirroredBackward) {
  RobustnessOptions o;
  for (std::uint64_t seed = 1; seed < 200; ++seed) {
    const env::Push f = scheduled_push(o, seed, 0.01, 700, +1), b = scheduled_push(o, seed, 0.01, 700, -1);
    EXPECT_GE(f.start, o.push_earliest);
    EXPECT_LE(f.start, o.push_latest + 1e-12);
    EXPECT_NEAR(f.start / 0.01, std::round(f.start / 0.01), 1e-6);
    EXPECT_EQ(f.start, b.start);
    EXPECT_DOUBLE_EQ(f.force, 70.0);
    EXPECT_DOUBLE_EQ(b.force, -70.0);
    EXPECT_EQ(f.duration, 0.2);
  }
  EXPECT_NE(scheduled_push(o, 1, 0.01, 700, 1).start, scheduled_push(o, 2, 0.01, 700, 1).start);
}

TEST(Robustness, InconsistentOptionsAreNamed) {
  RobustnessOptions o;
  EXPECT_FALSE(o.validate(10).has_value());
  EXPECT_NE(o.validate(7.5).value_or("").find("push_latest"), std::string::npos);  // recovery past the window
  o.push_latest = 2;
  EXPECT_NE(o.validate(10).value_or("").find("push_latest: expected >= push_earliest"), std::string::npos);
  o = {};
  o.block = 40;
  EXPECT_NE(o.validate(10).value_or("").find("block"), std::string::npos);
}

TEST(Robustness, EveryRolloutOfEveryConditionIsCountedPerBlockAndPush) {
  const Node root = io::load_yaml_file(kSource + "/pipeline.yaml");
  const auto healthy = load_subject(root, kSource, "healthy", kSource + "/data/params/healthy_tuned.par");
  const auto patient = load_subject(root, kSource, "patient", kSource + "/data/params/patient_tuned.par");
  RobustnessInputs in;
  in.healthy = healthy.get();
  in.patient = patient.get();
  in.env.episode_duration = 3;
  in.metrics.skip_initial = 0.5;
  in.seed = 77;
  RobustnessOptions o;
  o.episodes = 2;
  o.long_duration = 4;
  o.block = 2;
  o.push_earliest = 1.0;
  o.push_latest = 1.2;
  o.recovery_pre_window = 0.5;
  o.recovery_window = 0.5;
  const std::string path = ::testing::TempDir() + "/robustness_small.h5";
  const Node t = run_robustness(in, o, path, io::Provenance{}, nullptr);
  for (const char* c : {"healthy", "pathological"}) {
    const Node& lw = t.at("long_walk").at("conditions").at(c);
    EXPECT_LE(lw.at("falls").as_double(), 2.0);
    ASSERT_EQ(lw.at("blocks").items().size(), 2u) << c;  // [0.5, 2] and [2, 4]
    EXPECT_EQ(lw.at("blocks").items()[0].at("from").as_double(), 0.5);
    for (const Node& b : lw.at("blocks").items())
      EXPECT_EQ(b.at("mse").at("n").as_double() + b.at("mse").at("missing").as_double(), 2.0) << c;
    for (const char* d : {"forward", "backward"}) {
      const Node& p = t.at("push").at("conditions").at(c).at(d);
      EXPECT_EQ(p.at("push_time").at("rollouts").items().size(), 2u);
      EXPECT_LE(p.at("falls").as_double() + p.at("recovered").as_double(), 2.0);
      for (const Node& imp : p.at("impulse").at("rollouts").items())
        EXPECT_NEAR(std::abs(imp.as_double()), 0.1 * healthy->model->body_weight() * 0.2, 1e-6);
    }
  }
  EXPECT_FALSE(t.at("push").at("conditions").find("corrected"));  // no policy given: no corrected condition
  EXPECT_EQ(t.at("offsets").at("offset_std").as_double(), 4 * in.env.offset_std);
}

TEST(Robustness, DisabledRunsNothingAndSaysSo) {
  RobustnessInputs in;  // no subjects: nothing may be run
  RobustnessOptions o;
  o.enabled = false;
  const Node t = run_robustness(in, o, ::testing::TempDir() + "/robustness_off.h5", io::Provenance{}, nullptr);
  ASSERT_TRUE(t.find("enabled"));
  EXPECT_FALSE(t.at("enabled").as_bool());
  EXPECT_EQ(t.entries().size(), 1u);
}

}  // namespace
}  // namespace exo::study
