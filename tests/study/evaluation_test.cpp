// The evaluation's rollout: without a policy it is the reflex gait itself (no exo torque) recorded at the policy
// rate from t = 0; the same seed gives the same rollout.
#include <gtest/gtest.h>

#include "io/yaml.h"
#include "study/evaluation.h"

namespace exo::study {
namespace {

const std::string kSource = EXO_SOURCE_DIR;

TEST(Evaluation, RolloutWithoutPolicyIsTheReflexGaitAtThePolicyRate) {
  const Node root = io::load_yaml_file(kSource + "/pipeline.yaml");
  const auto s = load_subject(root, kSource, "healthy", kSource + "/data/params/healthy_tuned.par");
  env::ExoEnvOptions o;
  o.episode_duration = 1.0;
  const Rollout a = run_rollout(*s, o, 7, nullptr);
  EXPECT_FALSE(a.fell);
  EXPECT_EQ(a.status, sim::SimStatus::kOk);
  EXPECT_NEAR(a.duration, 1.0, 1e-9);
  ASSERT_EQ(a.trajectory.samples(), std::lround(1.0 / o.policy_period) + 1);
  EXPECT_NEAR(a.trajectory.time[1] - a.trajectory.time[0], o.policy_period, 1e-12);
  EXPECT_EQ(a.trajectory.seed, 7);
  EXPECT_FALSE(a.trajectory.fell);
  EXPECT_GT(a.speed, 0.5);
  EXPECT_EQ(a.trajectory.exo_torque.values.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(a.trajectory.gait_state.values.cols(), 2);
  const Rollout b = run_rollout(*s, o, 7, nullptr);
  EXPECT_EQ(a.trajectory.q.values, b.trajectory.q.values);
  const Rollout c = run_rollout(*s, o, 8, nullptr);
  EXPECT_NE(a.trajectory.q.values, c.trajectory.q.values);  // seed 8 draws other start offsets
}

}  // namespace
}  // namespace exo::study
