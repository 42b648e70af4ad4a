#include "rl/ppo.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace exo::rl {
namespace {

RolloutBuffer three_step_buffer() {
  RolloutBuffer b;
  b.resize(3, 1, 1, 1);
  b.rewards << 1, 2, 3;
  b.values << 0.5, 1.0, 1.5;
  b.last_values << 2.0;
  return b;
}

TEST(Gae, MatchesHandComputedExample) {
  /* γ = 0.9, λ = 0.8: δ2 = 3 + 0.9·2 − 1.5 = 3.3, δ1 = 2 + 0.9·1.5 − 1 = 2.35, δ0 = 1 + 0.9·1 − 0.5 = 1.4;
     A2 = 3.3, A1 = 2.35 + 0.72·3.3 = 4.726, A0 = 1.4 + 0.72·4.726 = 4.80272 */
  RolloutBuffer b = three_step_buffer();
  compute_gae(0.9, 0.8, b);
  EXPECT_NEAR(b.advantages[2], 3.3, 1e-12);
  EXPECT_NEAR(b.advantages[1], 4.726, 1e-12);
  EXPECT_NEAR(b.advantages[0], 4.80272, 1e-12);
  EXPECT_NEAR(b.returns[0], 4.80272 + 0.5, 1e-12);
}

TEST(Gae, TerminationDropsTheSuccessorTruncationBootstraps) {
  RolloutBuffer b = three_step_buffer();
  b.terminated[1] = 1;  // episode ends at t = 1; t = 2 starts a new one
  compute_gae(0.9, 0.8, b);
  EXPECT_NEAR(b.advantages[1], 1.0, 1e-12);           // δ1 = 2 − 1
  EXPECT_NEAR(b.advantages[0], 1.4 + 0.72 * 1.0, 1e-12);
  EXPECT_NEAR(b.advantages[2], 3.3, 1e-12);

  RolloutBuffer c = three_step_buffer();
  c.truncated[1] = 1;  // time limit at t = 1: bootstrap from V(s_final) = 4
  c.bootstrap_values[1] = 4.0;
  compute_gae(0.9, 0.8, c);
  EXPECT_NEAR(c.advantages[1], 2 + 0.9 * 4.0 - 1.0, 1e-12);
  EXPECT_NEAR(c.advantages[0], 1.4 + 0.72 * 4.6, 1e-12);
}

TEST(Gae, EnvironmentsAreInterleavedByStep) {
  RolloutBuffer b;
  b.resize(2, 2, 1, 1);  // sample i = t·2 + e
  b.rewards << 1, 10, 2, 20;
  b.values << 0, 0, 0, 0;
  b.last_values << 0, 100;
  compute_gae(1.0, 1.0, b);
  EXPECT_DOUBLE_EQ(b.advantages[0], 3.0);    // env 0: 1 + 2
  EXPECT_DOUBLE_EQ(b.advantages[1], 130.0);  // env 1: 10 + 20 + 100
}

TEST(ScaleRewards, DividesByTheRunningStdOfTheDiscountedReturnAndResetsAtEpisodeEnds) {
  RolloutBuffer b;
  b.resize(3, 2, 1, 1);  // sample i = t·2 + e
  b.rewards << 1, 2, 3, 4, 5, 6;
  b.truncated[2] = 1;  // env 0 ends at t = 1
  Eigen::VectorXd R = Eigen::VectorXd::Zero(2);
  RunningNormalizer stats(1);
  stats.count = 0;
  scale_rewards(0.5, 100.0, b, R, stats);
  /* returns: t0 (1, 2); t1 (0.5+3, 1+4) = (3.5, 5); t2 env0 restarts: (5, 2.5+6) = (5, 8.5) */
  const double v0 = 0.25;                                        // var of {1, 2}
  EXPECT_NEAR(b.rewards[0], 1 / std::sqrt(v0 + 1e-8), 1e-9);
  Eigen::VectorXd all(4);
  all << 1, 2, 3.5, 5;
  const double v1 = (all.array() - all.mean()).square().mean();
  EXPECT_NEAR(b.rewards[3], 4 / std::sqrt(v1 + 1e-8), 1e-9);
  EXPECT_NEAR(R[0], 5.0, 1e-12);
  EXPECT_NEAR(R[1], 8.5, 1e-12);
  EXPECT_DOUBLE_EQ(stats.count, 6.0);
  RolloutBuffer c;
  c.resize(1, 1, 1, 1);
  c.rewards << 1e6;
  Eigen::VectorXd R1 = Eigen::VectorXd::Constant(1, 1.0);
  RunningNormalizer s1(1);
  scale_rewards(0.99, 10.0, c, R1, s1);
  EXPECT_DOUBLE_EQ(c.rewards[0], 10.0);  // clipped
}

struct LossCase {
  double clip_vf;
  double ent_coef;
};

class PpoLossGrad : public ::testing::TestWithParam<LossCase> {};

TEST_P(PpoLossGrad, MatchesFiniteDifferences) {
  PolicyOptions po;
  po.observation_size = 3;
  po.action_size = 2;
  po.actor_hidden = {8, 6};
  po.critic_hidden = {7};
  ActorCritic<double> ac(po);
  Eigen::VectorXd p(ac.num_params());
  Rng rng(21);
  ac.init(p.data(), rng);
  for (int i = 0; i < p.size(); ++i) p[i] += 0.3 * rng.normal();  // move off the tiny-output init
  const int B = 12;
  PpoMinibatch<double> mb;
  mb.obs.resize(3, B);
  mb.actions.resize(2, B);
  for (int i = 0; i < mb.obs.size(); ++i) mb.obs.data()[i] = rng.normal();
  for (int i = 0; i < mb.actions.size(); ++i) mb.actions.data()[i] = rng.normal();
  ActorCritic<double>::Workspace ws0;
  const Eigen::MatrixXd mean = ac.mean_action(p.data(), mb.obs, ws0);
  const Eigen::MatrixXd val = ac.value(p.data(), mb.obs, ws0);
  const auto logp = gaussian_log_prob<double>(mb.actions, mean, ac.log_std(p.data()));
  mb.old_log_probs.resize(B);
  mb.old_values.resize(B);
  mb.advantages.resize(B);
  mb.returns.resize(B);
  for (int b = 0; b < B; ++b) {
    /* ratios spread over [e^-0.6, e^0.6] so that both clipped and unclipped branches occur */
    mb.old_log_probs[b] = logp[b] + (b % 2 ? 1 : -1) * (0.05 + 0.05 * (b % 6));
    mb.advantages[b] = rng.normal();
    mb.old_values[b] = val(0, b) + (b % 3 - 1) * 0.4;
    mb.returns[b] = val(0, b) + rng.normal();
  }
  PpoOptions o;
  o.clip_range_vf = GetParam().clip_vf;
  o.ent_coef = GetParam().ent_coef;
  PpoLossWorkspace<double> ws;
  Eigen::VectorXd g = Eigen::VectorXd::Zero(p.size());
  const PpoLossTerms t = compute_ppo_loss<double>(ac, p.data(), mb, o, 1.0 / B, ws, g.data());
  EXPECT_GT(t.clip_fraction, 0.0);
  EXPECT_LT(t.clip_fraction, 1.0);
  const double h = 1e-6;
  for (int i = 0; i < p.size(); ++i) {
    Eigen::VectorXd a = p, b = p;
    a[i] += h;
    b[i] -= h;
    const double fd = (compute_ppo_loss<double>(ac, a.data(), mb, o, 1.0 / B, ws, nullptr).loss -
                       compute_ppo_loss<double>(ac, b.data(), mb, o, 1.0 / B, ws, nullptr).loss) /
                      (2 * h);
    EXPECT_NEAR(fd, g[i], 1e-6 * std::max(1.0, std::abs(fd))) << "param " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Variants, PpoLossGrad,
                         ::testing::Values(LossCase{0.0, 0.0}, LossCase{0.2, 0.0}, LossCase{0.0, 0.01},
                                           LossCase{0.3, 0.05}),
                         [](const auto& info) {
                           return std::string(info.param.clip_vf > 0 ? "value_clip" : "no_value_clip") +
                                  (info.param.ent_coef > 0 ? "_entropy" : "");
                         });

RolloutBuffer regression_buffer(Rng& rng, int n) {
  /* a one-step bandit: reward = −(a − obs)² so the best mean action equals the observation */
  RolloutBuffer b;
  b.resize(n, 1, 1, 1);
  for (int i = 0; i < n; ++i) {
    b.obs(0, i) = static_cast<float>(rng.uniform(-1, 1));
    b.actions(0, i) = static_cast<float>(rng.normal());
    b.log_probs[i] = -0.5 * b.actions(0, i) * b.actions(0, i) - 0.5 * std::log(2 * 3.141592653589793);
    b.values[i] = 0;
    b.rewards[i] = -std::pow(b.actions(0, i) - b.obs(0, i), 2);
    b.terminated[i] = 1;
  }
  compute_gae(0.99, 0.95, b);
  return b;
}

/* a 1-D actor-critic whose initial σ = 1 is the bandit buffer's behaviour policy (first ratios ≈ 1) */
PolicyOptions bandit_policy_options() {
  PolicyOptions po;
  po.observation_size = 1;
  po.action_size = 1;
  po.actor_hidden = {16};
  po.critic_hidden = {16};
  po.initial_std = 1.0;
  return po;
}

Eigen::VectorXf initial_params(const ActorCritic<float>& ac, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::VectorXf p(ac.num_params());
  ac.init(p.data(), rng);
  return p;
}

/* update_ppo from p0 with a fresh Adam state, minibatch seed 9 and `threads` workers */
std::pair<Eigen::VectorXf, PpoStats> run_update(const ActorCritic<float>& ac, const Eigen::VectorXf& p0,
                                                const RolloutBuffer& buf, const PpoOptions& o, double lr,
                                                int threads) {
  Eigen::VectorXf p = p0;
  AdamState<float> adam;
  Rng rng(9);
  WorkerPool pool(threads);
  PpoUpdateWorkspace ws;
  const PpoStats s = update_ppo(ac, p, adam, buf, o, lr, rng, pool, ws);
  EXPECT_EQ(adam.t, s.gradient_steps);
  return {p, s};
}

TEST(UpdatePpo, ImprovesTheSurrogateAndIsDeterministic) {
  ActorCritic<float> ac(bandit_policy_options());
  const Eigen::VectorXf p0 = initial_params(ac, 3);
  Rng data_rng(5);
  const RolloutBuffer buf = regression_buffer(data_rng, 512);
  PpoOptions o;
  o.n_epochs = 4;
  o.minibatch_size = 64;
  auto run = [&](int threads) {
    const auto [p, s] = run_update(ac, p0, buf, o, 3e-4, threads);
    EXPECT_EQ(s.gradient_steps, 4 * 8);
    return p;
  };
  const Eigen::VectorXf a = run(1), b = run(1), c = run(2);
  EXPECT_EQ(a, b);  // same seed → bit-identical
  EXPECT_EQ(a, c);  // and for any thread count (ThreadCountDoesNotChangeTheBytes)
  /* the surrogate of the updated policy on the same batch is better than the old one's */
  PpoMinibatch<float> mb;
  mb.obs = buf.obs;
  mb.actions = buf.actions;
  mb.old_log_probs = buf.log_probs.cast<float>();
  mb.old_values = buf.values.cast<float>();
  mb.advantages = buf.advantages.cast<float>();
  mb.returns = buf.returns.cast<float>();
  PpoLossWorkspace<float> lw;
  const double before = compute_ppo_loss<float>(ac, p0.data(), mb, o, 1.0 / buf.size(), lw, nullptr).loss;
  const double after = compute_ppo_loss<float>(ac, a.data(), mb, o, 1.0 / buf.size(), lw, nullptr).loss;
  EXPECT_LT(after, before - 0.05);
}

TEST(UpdatePpo, ThreadCountDoesNotChangeTheBytes) {
  /* minibatches of 200 = gradient chunks of 128 and 72; a norm over two parameter blocks */
  PolicyOptions po = bandit_policy_options();
  po.actor_hidden = {128, 128};
  po.critic_hidden = {128};
  ActorCritic<float> ac(po);
  ASSERT_GT(ac.num_params(), kPpoNormBlock);
  const Eigen::VectorXf p0 = initial_params(ac, 4);
  Rng data_rng(6);
  const RolloutBuffer buf = regression_buffer(data_rng, 600);
  PpoOptions o;
  o.n_epochs = 2;
  o.minibatch_size = 200;
  o.clip_per_network = true;
  const auto [p1, s1] = run_update(ac, p0, buf, o, 1e-3, 1);
  EXPECT_EQ(s1.gradient_steps, 2 * 3);
  EXPECT_NE(p1, p0);
  for (int threads : {2, 3, 5}) {
    const auto [p, s] = run_update(ac, p0, buf, o, 1e-3, threads);
    EXPECT_EQ(p, p1) << threads << " threads";
    EXPECT_EQ(s.grad_norm, s1.grad_norm) << threads << " threads";
    EXPECT_EQ(s.loss, s1.loss) << threads << " threads";
  }
}

TEST(UpdatePpo, PerNetworkClipKeepsTheActorStepIndependentOfTheRewardScale) {
  /* rewards × 1000: the normalised advantages (so the actor's gradient) stay the same, the critic's gradient grows
   * 1000-fold. Under one global clip the critic then sets the clip factor of the actor's step; clipped per network
   * the actor's parameters end where they end at scale 1 */
  ActorCritic<float> ac(bandit_policy_options());
  Rng init(3);
  Eigen::VectorXf p0(ac.num_params());
  ac.init(p0.data(), init);
  auto actor_after = [&](double reward_scale, bool per_network) {
    Rng data_rng(5);
    RolloutBuffer buf = regression_buffer(data_rng, 512);
    buf.rewards *= reward_scale;
    compute_gae(0.99, 0.95, buf);
    PpoOptions o;
    o.n_epochs = 4;
    o.minibatch_size = 64;
    o.clip_per_network = per_network;
    Eigen::VectorXf p = p0;
    AdamState<float> adam;
    Rng rng(9);
    WorkerPool pool(2);
    PpoUpdateWorkspace ws;
    (void)update_ppo(ac, p, adam, buf, o, 3e-3, rng, pool, ws);
    return Eigen::VectorXf(p.head(ac.critic_offset()));
  };
  const double per_net = (actor_after(1, true) - actor_after(1000, true)).cwiseAbs().maxCoeff();
  const double global = (actor_after(1, false) - actor_after(1000, false)).cwiseAbs().maxCoeff();
  const double moved = (actor_after(1, true) - Eigen::VectorXf(p0.head(ac.critic_offset()))).cwiseAbs().maxCoeff();
  EXPECT_GT(moved, 1e-3);
  EXPECT_LT(per_net, 1e-3 * moved);
  EXPECT_GT(global, 10 * per_net);
}

TEST(UpdatePpo, KlEarlyStopEndsTheEpochs) {
  ActorCritic<float> ac(bandit_policy_options());
  Rng init(3);
  Eigen::VectorXf p(ac.num_params());
  ac.init(p.data(), init);
  Rng data_rng(5);
  const RolloutBuffer buf = regression_buffer(data_rng, 512);
  PpoOptions o;
  o.n_epochs = 50;
  o.target_kl = 1e-4;
  AdamState<float> adam;
  Rng rng(1);
  WorkerPool pool(1);
  PpoUpdateWorkspace ws;
  const PpoStats s = update_ppo(ac, p, adam, buf, o, 3e-3, rng, pool, ws);
  EXPECT_TRUE(s.stopped_early);
  EXPECT_LT(s.gradient_steps, 50 * 8);
  EXPECT_GT(s.gradient_steps, 0);
}

TEST(PpoOptions, ValidateRejectsBadValues) {
  PpoOptions o;
  EXPECT_FALSE(o.validate().has_value());
  o.gamma = 1.5;
  EXPECT_TRUE(o.validate().has_value());
  o = PpoOptions{};
  o.minibatch_size = 1;
  EXPECT_TRUE(o.validate().has_value());
}

TEST(ExplainedVariance, IsOneForPerfectAndZeroForConstantPrediction) {
  Eigen::VectorXd y(4), c = Eigen::VectorXd::Constant(4, 2.5);
  y << 1, 2, 3, 4;
  EXPECT_DOUBLE_EQ(explained_variance(y, y), 1.0);
  EXPECT_DOUBLE_EQ(explained_variance(c, y), 0.0);
}

}  // namespace
}  // namespace exo::rl
