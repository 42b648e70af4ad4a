// Toy-task proofs of the training loop: PPO solves a point-mass reach, GAIL with a pure discriminator reward
// imitates a scripted expert, a resumed run equals an uninterrupted one bit for bit.
#include "rl/trainer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "io/checkpoint.h"
#include "rl/toy_envs.h"
#include "testing/error_of.h"
#include "testing/scratch_dir.h"

namespace exo::rl {
namespace {

std::vector<std::unique_ptr<Env>> point_masses(int n, const PointMassOptions& o = {}) {
  std::vector<std::unique_ptr<Env>> v;
  for (int i = 0; i < n; ++i) v.push_back(std::make_unique<PointMassEnv>(o));
  return v;
}

/* runs a controller on fresh episodes (seeds seed0 …); returns visited states, next states and the mean return */
template <class Controller>
double run_episodes(Controller act, int n_episodes, std::uint64_t seed0, Eigen::MatrixXd* states,
                    Eigen::MatrixXd* next_states) {
  std::vector<Eigen::Vector4d> s, sn;
  double total = 0;
  for (int ep = 0; ep < n_episodes; ++ep) {
    PointMassEnv env;
    std::vector<double> o = env.reset(seed0 + ep);
    for (;;) {
      const std::array<double, 2> a = act(o);
      const StepResult r = env.step(std::vector<double>{a[0], a[1]});
      s.emplace_back(o[0], o[1], o[2], o[3]);
      sn.emplace_back(r.observation[0], r.observation[1], r.observation[2], r.observation[3]);
      total += r.reward;
      o = r.observation;
      if (r.terminated || r.truncated) break;
    }
  }
  for (auto [m, v] : {std::pair{states, &s}, std::pair{next_states, &sn}}) {
    if (!m) continue;
    m->resize(4, static_cast<int>(v->size()));
    for (size_t i = 0; i < v->size(); ++i) m->col(static_cast<int>(i)) = (*v)[i];
  }
  return total / n_episodes;
}

std::array<double, 2> policy_action(const Trainer& tr, const std::vector<double>& o) {
  const Eigen::MatrixXd a = tr.act_deterministic(Eigen::Map<const Eigen::MatrixXd>(o.data(), 4, 1));
  return {a(0, 0), a(1, 0)};
}

/* 1-D Wasserstein-1 distance between the empirical distributions of row `dim` (quantile integral, 1000 points) */
double wasserstein1(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, int dim) {
  std::vector<double> x(a.cols()), y(b.cols());
  for (int i = 0; i < a.cols(); ++i) x[i] = a(dim, i);
  for (int i = 0; i < b.cols(); ++i) y[i] = b(dim, i);
  std::sort(x.begin(), x.end());
  std::sort(y.begin(), y.end());
  double s = 0;
  for (int k = 0; k < 1000; ++k) {
    const double q = (k + 0.5) / 1000;
    s += std::abs(x[static_cast<size_t>(q * x.size())] - y[static_cast<size_t>(q * y.size())]);
  }
  return s / 1000;
}

TrainerOptions small_options() {
  TrainerOptions o;
  o.seed = 3;
  o.policy.actor_hidden = {64, 64};
  o.policy.critic_hidden = {64, 64};
  o.policy.initial_std = 0.5;
  o.ppo.n_steps = 256;
  o.ppo.minibatch_size = 256;
  o.ppo.n_epochs = 10;
  o.ppo.learning_rate = 1e-3;
  o.ppo.gamma = 0.98;
  return o;
}

TEST(Trainer, PpoSolvesPointMassReach) {
  /* reference returns over 100 evaluation episodes: holding still −38.8, the scripted PD controller −8.5 */
  constexpr double kTargetReturn = -9.5;
  constexpr std::int64_t kBudget = 80'000;
  VecEnv venv(point_masses(4), 11, 1);
  TrainerOptions o = small_options();
  o.total_steps = kBudget;
  Trainer tr(o, venv);
  const double before = run_episodes([&](const auto& ob) { return policy_action(tr, ob); }, 100, 9000, nullptr, nullptr);
  tr.train(nullptr);
  EXPECT_GE(tr.steps(), kBudget);
  EXPECT_LT(tr.steps(), kBudget + 1024);
  const double after = run_episodes([&](const auto& ob) { return policy_action(tr, ob); }, 100, 9000, nullptr, nullptr);
  const double pd = run_episodes([](const auto& ob) { return PointMassEnv::pd_action(ob, {0.0, 0.0}); }, 100, 9000,
                                 nullptr, nullptr);
  EXPECT_LT(before, -30.0);
  EXPECT_GT(after, kTargetReturn) << "PD reference " << pd;
}

struct GailCase {
  GradientPenalty penalty;
  double lambda;
  LoopOrder order = LoopOrder::kDiscriminatorFirst;
  DiscriminatorInput input = DiscriminatorInput::kState;
};

class GailToy : public ::testing::TestWithParam<GailCase> {};

TEST_P(GailToy, PureDiscriminatorRewardImitatesScriptedExpert) {
  /* the expert steers to (0.6, −0.4); the learner sees only r = −log(1 − D + ε), never the target */
  const std::array<double, 2> target{0.6, -0.4};
  auto expert = [&](const std::vector<double>& ob) { return PointMassEnv::pd_action(ob, target); };
  ExpertData ex;
  run_episodes(expert, 100, 5000, &ex.observations, &ex.next_observations);
  VecEnv venv(point_masses(4), 11, 1);
  TrainerOptions o = small_options();
  o.total_steps = 300'000;
  o.gail.enabled = true;
  o.gail.discriminator.learning_rate = 1e-3;
  o.gail.discriminator.updates_per_iteration = 20;
  o.gail.discriminator.batch_size = 256;
  o.gail.discriminator.penalty = GetParam().penalty;
  o.gail.discriminator.penalty_weight = GetParam().lambda;
  o.gail.loop_order = GetParam().order;
  o.gail.discriminator.input = GetParam().input;
  o.reward_weights = {{"disc", 1.0}};
  Trainer tr(o, venv, &ex);
  Eigen::MatrixXd e_states, l_states;
  run_episodes(expert, 50, 9000, &e_states, nullptr);
  auto distance = [&] {
    run_episodes([&](const auto& ob) { return policy_action(tr, ob); }, 50, 9000, &l_states, nullptr);
    return 0.5 * (wasserstein1(l_states, e_states, 0) + wasserstein1(l_states, e_states, 1));
  };
  const double d0 = distance();
  std::vector<double> acc;
  tr.train([&](const Progress&, const LogRow& row) {
    acc.push_back(0.5 * (row.at("disc/accuracy_expert") + row.at("disc/accuracy_policy")));
    return true;
  });
  const double d1 = distance();
  /* position W1 (mean over x, y) from ≈ 0.49 m to below 0.1 m */
  EXPECT_GT(d0, 0.4);
  EXPECT_LT(d1, 0.1);
  /* the discriminator first tells them apart, then its accuracy falls towards ½ */
  const double early = *std::max_element(acc.begin(), acc.begin() + 30);
  double late = 0;
  for (size_t i = acc.size() - 30; i < acc.size(); ++i) late += acc[i] / 30;
  EXPECT_GT(early, 0.75);
  EXPECT_GT(late, 0.35);
  EXPECT_LT(late, 0.68);
}

INSTANTIATE_TEST_SUITE_P(Penalties, GailToy,
                         ::testing::Values(GailCase{GradientPenalty::kWganGp, 10.0}, GailCase{GradientPenalty::kR1, 1.0},
                                           GailCase{GradientPenalty::kWganGp, 10.0, LoopOrder::kPolicyFirst,
                                                    DiscriminatorInput::kTransition},
                                           GailCase{GradientPenalty::kWganGp, 10.0, LoopOrder::kDiscriminatorFirst,
                                                    DiscriminatorInput::kNextState}),
                         [](const auto& info) {
                           std::string n = info.param.penalty == GradientPenalty::kR1 ? "r1" : "wgan_gp";
                           if (info.param.order == LoopOrder::kPolicyFirst) n += "_policy_first";
                           if (info.param.input != DiscriminatorInput::kState) n += std::string("_") + to_string(info.param.input);
                           return n;
                         });

TrainerOptions resume_options(LoopOrder order) {
  TrainerOptions o = small_options();
  o.policy.actor_hidden = {16, 16};
  o.policy.critic_hidden = {16};
  o.ppo.n_steps = 40;  // 3 envs × 40 = 120 samples, minibatch 32: a ragged tail too
  o.ppo.minibatch_size = 32;
  o.ppo.n_epochs = 3;
  o.ppo.anneal_lr = true;
  o.ppo.clip_range_vf = 0.2;
  o.threads = 2;
  o.total_steps = 6 * 120;
  o.gail.enabled = true;
  o.gail.loop_order = order;
  o.gail.discriminator.hidden = {8, 8};
  o.gail.discriminator.input = DiscriminatorInput::kTransition;
  o.gail.discriminator.batch_size = 16;
  o.gail.warmup_iterations = 2;
  o.gail.warmup_updates = 4;
  o.reward_weights = {{"disc", 0.5}, {"distance", 1.0}, {"crash", 1.0}};
  o.normalize_rewards = true;  // its running return statistics are part of the snapshot too
  return o;
}

std::vector<double> without_time(const LogRow& r) {
  std::vector<double> v;
  for (size_t i = 0; i < r.names.size(); ++i)
    if (!rl::is_timing_column(r.names[i])) v.push_back(r.values[i]);
  return v;
}

class Resume : public ::testing::TestWithParam<LoopOrder> {};

TEST_P(Resume, ResumedRunEqualsUninterruptedBitForBit) {
  PointMassOptions pm;
  pm.horizon = 17;  // episodes end mid-rollout, so the snapshot holds half-finished episodes
  ExpertData ex;
  run_episodes([](const auto& ob) { return PointMassEnv::pd_action(ob, {0.6, -0.4}); }, 10, 5000, &ex.observations,
               &ex.next_observations);
  const TrainerOptions o = resume_options(GetParam());

  VecEnv full_env(point_masses(3, pm), 21, 2);
  Trainer full(o, full_env, &ex);
  std::vector<std::vector<double>> full_rows;
  full.train([&](const Progress&, const LogRow& row) {
    full_rows.push_back(without_time(row));
    return true;
  });
  ASSERT_EQ(full_rows.size(), 6u);

  std::vector<std::vector<double>> rows;
  Snapshot snap;
  {
    VecEnv env(point_masses(3, pm), 21, 1);  // another env thread count: results must not change
    Trainer first(o, env, &ex);
    first.train([&](const Progress& p, const LogRow& row) {
      rows.push_back(without_time(row));
      return p.iteration < 3;
    });
    snap = first.snapshot();
  }
  VecEnv env(point_masses(3, pm), 21, 2);
  Trainer second(o, env, &ex);
  second.restore(snap);
  EXPECT_EQ(second.iteration(), 3);
  second.train([&](const Progress&, const LogRow& row) {
    rows.push_back(without_time(row));
    return true;
  });
  ASSERT_EQ(rows.size(), 6u);
  for (size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(rows[i], full_rows[i]) << "log row " << i;
  EXPECT_EQ(second.policy_params(), full.policy_params());
  EXPECT_EQ(second.discriminator_params(), full.discriminator_params());
  EXPECT_EQ(second.observation_normalizer().mean, full.observation_normalizer().mean);
  EXPECT_EQ(second.discriminator_normalizer().var, full.discriminator_normalizer().var);
  auto a = second.snapshot().arrays, b = full.snapshot().arrays;
  a["counters"].pop_back();  // wall-clock seconds spent training
  b["counters"].pop_back();
  EXPECT_EQ(a, b);
}

INSTANTIATE_TEST_SUITE_P(LoopOrders, Resume, ::testing::Values(LoopOrder::kDiscriminatorFirst, LoopOrder::kPolicyFirst),
                         [](const auto& info) {
                           return info.param == LoopOrder::kPolicyFirst ? "policy_first" : "discriminator_first";
                         });

TEST(SnapshotPolicy, ActsLikeTheTrainerFromTheSnapshotAlone) {
  VecEnv env(point_masses(2), 1, 1);
  TrainerOptions o = small_options();
  o.policy.actor_hidden = {32, 16};
  o.policy.activation = Activation::kRelu;
  o.ppo.n_steps = 64;
  o.total_steps = 256;
  Trainer tr(o, env);
  tr.train(nullptr);
  const SnapshotPolicy sp(tr.snapshot());
  EXPECT_EQ(sp.options().actor_hidden, (std::vector<int>{32, 16}));
  const Eigen::MatrixXd obs = Eigen::MatrixXd::Random(4, 5) * 3.0;
  EXPECT_EQ(sp.act(obs), tr.act_deterministic(obs));
  Snapshot broken = tr.snapshot();
  broken.arrays["policy/params"].pop_back();
  EXPECT_THROW(SnapshotPolicy{broken}, InputError);
}

/* 1-D task with a constant observation: reward 1 per step, truncated at the horizon or terminated there */
class CountdownEnv : public Env {
 public:
  explicit CountdownEnv(bool terminate) : terminate_(terminate) {}
  int observation_size() const override { return 1; }
  int action_size() const override { return 1; }
  std::vector<std::string> reward_term_names() const override { return {"one"}; }
  std::vector<double> reset(std::uint64_t) override {
    t_ = 0;
    return {0.5};
  }
  StepResult step(std::span<const double>) override {
    StepResult r;
    ++t_;
    r.observation = {t_ == 3 ? 2.0 : 0.5};  // a distinct final observation
    r.reward = 1.0;
    r.info.reward_terms = {1.0};
    r.terminated = terminate_ && t_ == 3;
    r.truncated = !terminate_ && t_ == 3;
    return r;
  }

 private:
  bool terminate_;
  int t_ = 0;
};

TEST(Trainer, TruncationBootstrapsFromTheFinalObservationTerminationDoesNot) {
  for (bool terminate : {false, true}) {
    std::vector<std::unique_ptr<Env>> v;
    v.push_back(std::make_unique<CountdownEnv>(terminate));
    VecEnv env(std::move(v), 1, 1);
    TrainerOptions o = small_options();
    o.normalize_observations = false;
    o.ppo.n_steps = 6;
    o.ppo.minibatch_size = 6;
    o.total_steps = 6;
    Trainer tr(o, env);
    /* values of the initial parameters (the rollout's) */
    ActorCritic<float>::Workspace ws;
    Eigen::MatrixXf x(1, 2);
    x << 0.5f, 2.0f;
    const Eigen::MatrixXf V = tr.policy().value(tr.policy_params().data(), x, ws);
    tr.iterate();
    const RolloutBuffer& b = tr.last_rollout();
    for (int i : {2, 5}) {
      EXPECT_EQ(b.truncated[i], terminate ? 0 : 1);
      EXPECT_EQ(b.terminated[i], terminate ? 1 : 0);
      EXPECT_EQ(b.bootstrap_values[i], terminate ? 0.0 : static_cast<double>(V(0, 1)));
      const double next = terminate ? 0.0 : o.ppo.gamma * static_cast<double>(V(0, 1));
      EXPECT_NEAR(b.advantages[i], 1.0 + next - static_cast<double>(V(0, 0)), 1e-12);
    }
    EXPECT_EQ(b.truncated[1] + b.terminated[1], 0);
    EXPECT_NE(V(0, 1), 0.0f);
  }
}

TEST(Trainer, RestoreRejectsAnotherConfiguration) {
  VecEnv env(point_masses(2), 1, 1);
  TrainerOptions o = small_options();
  Trainer a(o, env);
  o.policy.actor_hidden = {32};
  Trainer b(o, env);
  EXPECT_THROW(b.restore(a.snapshot()), InputError);
}

/* A checkpoint whose trailer is valid but whose numbers are not: written with io::save_checkpoint, read back with
   io::load_checkpoint, refused on restore and by SnapshotPolicy with an InputError naming the file, the array and
   the index, instead of NaN actions downstream. */
struct Corruption {
  const char* array;
  std::size_t index;
  double value;
  const char* expect;  // in the message after "<array>[<index>]"
};

TEST(Trainer, CheckpointValuesAreValidatedOnLoad) {
  VecEnv env(point_masses(2), 1, 1);
  TrainerOptions o = small_options();
  o.ppo.n_steps = 16;
  o.ppo.minibatch_size = 16;
  o.ppo.n_epochs = 1;
  o.total_steps = 32;
  o.gail.enabled = true;
  o.gail.discriminator.hidden = {8};
  o.gail.discriminator.batch_size = 8;
  o.reward_weights = {{"disc", 1.0}, {"distance", 1.0}};
  ExpertData ex;
  run_episodes([](const auto& ob) { return PointMassEnv::pd_action(ob, {0.6, -0.4}); }, 2, 5000, &ex.observations,
               &ex.next_observations);
  Trainer tr(o, env, &ex);
  tr.train(nullptr);
  const Snapshot good = tr.snapshot();
  const testing::ScratchDir scratch;
  const std::string path = scratch.file("policy.ckpt");
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<Corruption> cases = {
      {"policy/params", 17, nan, "[17] is NaN"},
      {"policy/params", 3, 1e300, "[3] = 1.0000000000000001e+300 is outside the float range"},
      {"policy/adam_m", 0, inf, "[0] is inf"},
      {"policy/adam_v", 5, -1e-3, "[5] = -0.001 is negative"},
      {"obs_norm/var", 2, -0.5, "[2] = -0.5 is negative"},
      {"obs_norm/mean", 1, nan, "[1] is NaN"},
      {"obs_norm/count", 0, -3, "[0] = -3 is not positive"},
      {"disc/params", 4, nan, "[4] is NaN"},
      {"disc_norm/var", 0, inf, "[0] is inf"},
      {"reward_norm/var", 0, -1, "[0] = -1 is negative"},
      {"counters", 1, 2.5, "[1] = 2.5 is not a whole number"},
      {"counters", 0, -1, "[0] = -1 is negative"},
      {"counters", 4, nan, "[4] is NaN"},
      {"policy/adam_t", 0, 1.5, "[0] = 1.5 is not a whole number"},
      {"episodes/current_length", 1, -2, "[1] = -2 is negative"},
      {"venv/observations", 3, nan, "[3] is NaN"},
  };
  for (const Corruption& c : cases) {
    Snapshot bad = good;
    ASSERT_GT(bad.arrays.at(c.array).size(), c.index) << c.array;
    bad.arrays.at(c.array)[c.index] = c.value;
    io::save_checkpoint(path, {bad.arrays, bad.texts});
    const io::CheckpointData d = io::load_checkpoint(path);  // the trailer is valid
    const std::string want = path + ": " + c.array + c.expect;
    VecEnv env2(point_masses(2), 1, 1);
    Trainer fresh(o, env2, &ex);
    EXPECT_EQ(testing::error_of([&] { fresh.restore({d.arrays, d.texts}, path); }), want);
    const bool policy_array = std::string(c.array) == "policy/params" || std::string(c.array).rfind("obs_norm/", 0) == 0;
    if (policy_array) {
      EXPECT_EQ(testing::error_of([&] { SnapshotPolicy{Snapshot{d.arrays, d.texts}, path}; }), want);
    }
  }
  /* the uncorrupted checkpoint restores and acts */
  io::save_checkpoint(path, {good.arrays, good.texts});
  const io::CheckpointData d = io::load_checkpoint(path);
  VecEnv env3(point_masses(2), 1, 1);
  Trainer fresh(o, env3, &ex);
  EXPECT_NO_THROW(fresh.restore({d.arrays, d.texts}, path));
  EXPECT_NO_THROW(SnapshotPolicy(Snapshot{d.arrays, d.texts}, path));

  /* finite but absurd: an observation the environment's restored state does not give, a normaliser that has seen
     more than was trained, options of another config (issue 31, item 9) */
  const auto refused = [&](const Snapshot& bad) {
    VecEnv env4(point_masses(2), 1, 1);
    Trainer t4(o, env4, &ex);
    return testing::error_of([&] { t4.restore(bad, path); });
  };
  Snapshot far = good;
  far.arrays.at("venv/observations")[0] = -1e9;
  EXPECT_NE(refused(far).find("venv/observations: environment 0, entry 0: saved -1000000000"), std::string::npos)
      << refused(far);
  Snapshot counted = good;
  counted.arrays.at("obs_norm/count")[0] += 1000;
  EXPECT_NE(refused(counted).find("obs_norm/count"), std::string::npos) << refused(counted);
  EXPECT_NE(refused(counted).find("does not fit 32 steps trained"), std::string::npos) << refused(counted);
  Snapshot other = good;
  std::string& opts = other.texts.at("policy/options");
  ASSERT_NE(opts.find("std0="), std::string::npos);
  opts.replace(opts.find("std0="), 5, "std0=0.7");
  EXPECT_NE(refused(other).find("expected policy options"), std::string::npos) << refused(other);
}

TEST(Trainer, RewardMixingUsesNamedTermsAndRejectsUnknownOnes) {
  VecEnv env(point_masses(2), 1, 1);
  TrainerOptions o = small_options();
  o.ppo.n_steps = 8;
  o.total_steps = 16;
  o.reward_weights = {{"distance", 2.0}, {"effort", -1.0}};
  Trainer tr(o, env);
  const LogRow& row = tr.iterate();
  EXPECT_NEAR(row.at("rollout/reward_mean"), 2.0 * row.at("rollout/r_distance") - row.at("rollout/r_effort"), 1e-12);
  o.reward_weights = {{"speed", 1.0}};
  EXPECT_THROW((void)Trainer(o, env), InputError);
  o.reward_weights = {{"disc", 1.0}};  // GAIL not enabled
  EXPECT_THROW((void)Trainer(o, env), InputError);
}

TEST(Trainer, EpisodeReturnIsTheRewardOptimisedNotTheEnvironmentsOwn) {
  /* weights 3·distance + 3·crash: rollout/ep_rew_mean is 3 × the episode sums of those terms, while
   * rollout/ep_env_rew_mean keeps the environment's own reward (distance + crash with no effort weight) */
  PointMassOptions pm;
  pm.horizon = 16;  // episodes end inside each 32-step rollout
  pm.effort_weight = 0.0;  // then the env's own reward is the distance term alone
  VecEnv env(point_masses(2, pm), 5, 1);
  TrainerOptions o = small_options();
  o.ppo.n_steps = 32;
  o.ppo.minibatch_size = 32;
  o.total_steps = 4 * 64;
  o.reward_weights = {{"distance", 3.0}, {"crash", 3.0}};
  Trainer tr(o, env);
  int rows = 0;
  tr.train([&](const Progress&, const LogRow& row) {
    const double opt = row.at("rollout/ep_rew_mean"), own = row.at("rollout/ep_env_rew_mean");
    EXPECT_TRUE(std::isfinite(opt));
    EXPECT_LT(own, 0.0);
    EXPECT_NEAR(opt, 3.0 * own, 1e-9 * std::abs(own));
    ++rows;
    return true;
  });
  EXPECT_EQ(rows, 4);
}

TEST(Trainer, LogHasSb3StyleColumnsAndProgressLineHasEta) {
  VecEnv env(point_masses(2), 1, 1);
  ExpertData ex;
  run_episodes([](const auto& ob) { return PointMassEnv::pd_action(ob, {0.0, 0.0}); }, 2, 1, &ex.observations,
               &ex.next_observations);
  TrainerOptions o = small_options();
  o.ppo.n_steps = 16;
  o.total_steps = 64;
  o.gail.enabled = true;
  o.reward_weights = {{"disc", 1.0}};
  Trainer tr(o, env, &ex);
  for (const char* c : {"rollout/ep_rew_mean", "rollout/r_distance", "rollout/r_disc", "train/approx_kl",
                        "train/clip_fraction", "train/explained_variance", "time/fps", "disc/accuracy_expert",
                        "disc/accuracy_policy", "disc/d_expert", "disc/d_policy", "disc/grad_norm", "disc/penalty"})
    EXPECT_NE(std::find(tr.log_columns().begin(), tr.log_columns().end(), c), tr.log_columns().end()) << c;
  const LogRow& row = tr.iterate();
  const std::string line = format_progress(tr.progress(), row);
  EXPECT_NE(line.find("32/64 steps (50.0 %)"), std::string::npos) << line;
  EXPECT_NE(line.find("ETA 0:00:0"), std::string::npos) << line;
}

}  // namespace
}  // namespace exo::rl
