#include "rl/env.h"

#include <gtest/gtest.h>

#include "rl/toy_envs.h"

namespace exo::rl {
namespace {

std::vector<std::unique_ptr<Env>> point_masses(int n, PointMassOptions o = {}) {
  std::vector<std::unique_ptr<Env>> v;
  for (int i = 0; i < n; ++i) v.push_back(std::make_unique<PointMassEnv>(o));
  return v;
}

Eigen::MatrixXd actions_at(int step, int n) {
  Eigen::MatrixXd a(2, n);
  for (int e = 0; e < n; ++e) a.col(e) << std::sin(0.3 * step + e), 1.5 * std::cos(0.2 * step - e);  // some > 1
  return a;
}

TEST(PointMass, ClipsActionsAndTruncatesAtTheHorizon) {
  PointMassOptions o;
  o.horizon = 3;
  PointMassEnv env(o);
  env.reset(1);
  const std::vector<double> big{5.0, -5.0}, unit{1.0, -1.0};
  PointMassEnv twin(o);
  twin.reset(1);
  const StepResult a = env.step(big), b = twin.step(unit);
  EXPECT_EQ(a.observation, b.observation);  // the env clips to [−1, 1]
  EXPECT_DOUBLE_EQ(a.info.reward_terms[1], -2.0);
  EXPECT_FALSE(a.truncated);
  env.step(big);
  const StepResult c = env.step(big);
  EXPECT_TRUE(c.truncated);
  EXPECT_FALSE(c.terminated);
}

TEST(PointMass, LeavingTheBoxTerminatesWithACrashTerm) {
  PointMassOptions o;
  o.bound = 1.05;
  o.start_range = 1.0;
  o.horizon = 1000;
  PointMassEnv env(o);
  env.reset(3);
  StepResult r;
  int steps = 0;
  do {
    r = env.step(std::vector<double>{1.0, 1.0});
    ++steps;
  } while (!r.terminated && steps < 1000);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_DOUBLE_EQ(r.info.reward_terms[2], -static_cast<double>(1000 - steps + 1));
}

TEST(VecEnv, ResultsDoNotDependOnTheThreadCount) {
  PointMassOptions o;
  o.horizon = 7;  // several auto-resets within the run
  VecEnv one(point_masses(5, o), 42, 1), two(point_masses(5, o), 42, 2), three(point_masses(5, o), 42, 3);
  for (int t = 0; t < 30; ++t) {
    const Eigen::MatrixXd a = actions_at(t, 5);
    const VecStep s1 = one.step(a), s2 = two.step(a), s3 = three.step(a);
    EXPECT_EQ(one.observations(), two.observations());
    EXPECT_EQ(one.observations(), three.observations());
    EXPECT_EQ(s1.rewards, s2.rewards);
    EXPECT_EQ(s1.reward_terms, s3.reward_terms);
    EXPECT_EQ(s1.truncated, s2.truncated);
    for (int e = 0; e < 5; ++e)
      if (s1.truncated[e]) {
        EXPECT_EQ(s1.final_observations.col(e), s3.final_observations.col(e));
      }
  }
}

TEST(VecEnv, AutoResetsWithDerivedSeedsAndKeepsTheFinalObservation) {
  PointMassOptions o;
  o.horizon = 2;
  VecEnv v(point_masses(2, o), 9, 1);
  PointMassEnv ref(o);
  EXPECT_EQ(v.observations().col(1), Eigen::Map<const Eigen::VectorXd>(ref.reset(v.episode_seed(1, 0)).data(), 4));
  v.step(actions_at(0, 2));
  const VecStep& s = v.step(actions_at(1, 2));
  EXPECT_TRUE(s.truncated[0] && s.truncated[1]);
  EXPECT_EQ(v.observations().col(1), Eigen::Map<const Eigen::VectorXd>(ref.reset(v.episode_seed(1, 1)).data(), 4));
  EXPECT_NE(s.final_observations.col(1), v.observations().col(1));
  EXPECT_NE(v.episode_seed(0, 1), v.episode_seed(1, 1));
}

TEST(VecEnv, SnapshotRestoreContinuesIdentically) {
  VecEnv a(point_masses(3), 5, 2), b(point_masses(3), 77, 1);
  EXPECT_TRUE(a.exact_resume_supported());
  for (int t = 0; t < 13; ++t) a.step(actions_at(t, 3));
  VecEnvState s = a.snapshot();
  VecEnv c(point_masses(3), 5, 1);
  c.restore(s);
  for (int t = 13; t < 80; ++t) {
    const Eigen::MatrixXd act = actions_at(t, 3);
    const Eigen::VectorXd ra = a.step(act).rewards, rc = c.step(act).rewards;
    EXPECT_EQ(ra, rc);
    EXPECT_EQ(a.observations(), c.observations());
  }
}

}  // namespace
}  // namespace exo::rl
