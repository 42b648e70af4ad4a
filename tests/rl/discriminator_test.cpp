#include "rl/discriminator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace exo::rl {
namespace {

using Md = Eigen::MatrixXd;
using Vd = Eigen::VectorXd;

class DiscGrad : public ::testing::TestWithParam<GradientPenalty> {};

TEST_P(DiscGrad, LossGradientMatchesFiniteDifferences) {
  DiscriminatorOptions o;
  o.hidden = {9, 7};
  o.penalty = GetParam();
  o.penalty_weight = 10.0;
  Discriminator<double> disc(3, o);
  Rng rng(17);
  Vd p(disc.num_params());
  disc.init(p.data(), rng);
  for (int i = 0; i < p.size(); ++i) p[i] += 0.2 * rng.normal();
  const int B = 6;
  Md xe(3, B), xp(3, B);
  for (int i = 0; i < xe.size(); ++i) {
    xe.data()[i] = 0.5 + rng.normal();
    xp.data()[i] = -0.5 + rng.normal();
  }
  Vd alpha(B);
  for (int b = 0; b < B; ++b) alpha[b] = rng.uniform();
  Discriminator<double>::Workspace ws;
  Vd g = Vd::Zero(p.size());
  const DiscriminatorLoss l = disc.compute_loss(p.data(), xe, xp, alpha, ws, g.data());
  if (GetParam() != GradientPenalty::kNone) {
    EXPECT_GT(l.penalty, 1e-3);
  }
  const double h = 1e-6;
  for (int i = 0; i < p.size(); ++i) {
    Vd a = p, b = p;
    a[i] += h;
    b[i] -= h;
    const double fd = (disc.compute_loss(a.data(), xe, xp, alpha, ws, nullptr).loss -
                       disc.compute_loss(b.data(), xe, xp, alpha, ws, nullptr).loss) /
                      (2 * h);
    EXPECT_NEAR(fd, g[i], 1e-6 * std::max(1.0, std::abs(fd))) << "param " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Penalties, DiscGrad,
                         ::testing::Values(GradientPenalty::kNone, GradientPenalty::kWganGp, GradientPenalty::kR1),
                         [](const auto& info) {
                           return info.param == GradientPenalty::kNone ? "none"
                                  : info.param == GradientPenalty::kR1 ? "r1"
                                                                       : "wgan_gp";
                         });

TEST(Discriminator, PenaltyValuesMatchTheirDefinitions) {
  /* a linear discriminator d = wᵀx + c has ∇ₓd = w everywhere: WGAN-GP = λ(‖w‖−1)², R1 = λ‖w‖² */
  DiscriminatorOptions o;
  o.hidden = {};
  o.penalty_weight = 10.0;
  Md xe = Md::Ones(2, 4), xp = Md::Zero(2, 4);
  Vd alpha = Vd::Constant(4, 0.3);
  Vd p(3);
  p << 3.0, 4.0, 0.5;  // ‖w‖ = 5
  o.penalty = GradientPenalty::kWganGp;
  Discriminator<double> wgan(2, o);
  Discriminator<double>::Workspace ws;
  EXPECT_NEAR(wgan.compute_loss(p.data(), xe, xp, alpha, ws, nullptr).penalty, 10.0 * 16.0, 1e-12);
  o.penalty = GradientPenalty::kR1;
  Discriminator<double> r1(2, o);
  const DiscriminatorLoss l = r1.compute_loss(p.data(), xe, xp, alpha, ws, nullptr);
  EXPECT_NEAR(l.penalty, 10.0 * 25.0, 1e-12);
  EXPECT_NEAR(l.grad_norm, 5.0, 1e-12);
  /* d_E = 7.5 → expert classified right; d_π = 0.5 → policy classified wrong */
  EXPECT_DOUBLE_EQ(l.accuracy_expert, 1.0);
  EXPECT_DOUBLE_EQ(l.accuracy_policy, 0.0);
  EXPECT_NEAR(l.bce, std::log1p(std::exp(-7.5)) + std::log1p(std::exp(0.5)), 1e-12);
}

TEST(Discriminator, RewardIsMinusLogOneMinusD) {
  DiscriminatorOptions o;
  o.hidden = {};
  Discriminator<double> disc(1, o);
  Vd p(2);
  p << 1.0, 0.0;  // d = x
  Md x(1, 3);
  x << -2.0, 0.0, 3.0;
  Discriminator<double>::Workspace ws;
  const Vd r = disc.reward(p.data(), x, ws);
  for (int b = 0; b < 3; ++b) {
    const double D = 1.0 / (1.0 + std::exp(-x(0, b)));
    EXPECT_NEAR(r[b], -std::log(1.0 - D + 1e-8), 1e-9);
  }
  EXPECT_NEAR(r[1], std::log(2.0), 1e-7);
}

TEST(Discriminator, TransitionInputConcatenatesNormalisedHalves) {
  DiscriminatorOptions o;
  o.input = DiscriminatorInput::kTransition;
  Discriminator<float> disc(2, o);
  EXPECT_EQ(disc.input_size(), 4);
  RunningNormalizer nz(2);
  nz.mean << 1.0, 2.0;
  Md s(2, 1), sn(2, 1);
  s << 2.0, 2.0;
  sn << 1.0, 5.0;
  Eigen::MatrixXf in;
  disc.make_input(nz, s, sn, in);
  EXPECT_NEAR(in(0, 0), 1.0f, 1e-6);
  EXPECT_NEAR(in(1, 0), 0.0f, 1e-6);
  EXPECT_NEAR(in(2, 0), 0.0f, 1e-6);
  EXPECT_NEAR(in(3, 0), 3.0f, 1e-6);
}

TEST(Discriminator, DefaultScoresTheNextStateSoTheRewardDependsOnTheAction) {
  /* the same s_t, two actions leading to different s_{t+1}: D(s') rewards them differently, D(s) cannot */
  DiscriminatorOptions o;
  EXPECT_EQ(o.input, DiscriminatorInput::kNextState);
  Discriminator<float> next(2, o);
  EXPECT_EQ(next.input_size(), 2);
  o.input = DiscriminatorInput::kState;
  Discriminator<float> state(2, o);
  Rng rng(3);
  Eigen::VectorXf p(next.num_params());
  next.init(p.data(), rng);
  RunningNormalizer nz(2);
  Md s(2, 2), sn(2, 2);
  s << 0.2, 0.2, -0.1, -0.1;  // one state, twice
  sn << 1.5, -1.5, 0.5, -0.7;  // where two different actions led
  Eigen::MatrixXf in_next, in_state;
  next.make_input(nz, s, sn, in_next);
  state.make_input(nz, s, sn, in_state);
  Discriminator<float>::Workspace ws;
  const Eigen::VectorXd r_next = next.reward(p.data(), in_next, ws);
  const Eigen::VectorXd r_state = state.reward(p.data(), in_state, ws);
  EXPECT_GT(std::abs(r_next[0] - r_next[1]), 1e-4);
  EXPECT_EQ(r_state[0], r_state[1]);
  EXPECT_NEAR(in_next(0, 0), 1.5f, 1e-6);  // unit normaliser: the next state itself
}

TEST(UpdateDiscriminator, SeparatesDistinctDistributions) {
  DiscriminatorOptions o;
  o.learning_rate = 1e-3;
  o.updates_per_iteration = 200;
  Discriminator<float> disc(2, o);
  Rng rng(2);
  Eigen::VectorXf p(disc.num_params());
  disc.init(p.data(), rng);
  ExpertData ex;
  ex.observations.resize(2, 500);
  Md pol(2, 500);
  for (int j = 0; j < 500; ++j) {
    ex.observations.col(j) << 1.0 + 0.3 * rng.normal(), 0.3 * rng.normal();
    pol.col(j) << -1.0 + 0.3 * rng.normal(), 0.3 * rng.normal();
  }
  ex.next_observations = ex.observations;
  AdamState<float> adam;
  RunningNormalizer nz(2);
  Discriminator<float>::Workspace ws;
  const DiscriminatorStats s = update_discriminator(disc, p, adam, nz, ex, pol, pol, rng, ws);
  EXPECT_EQ(s.updates, 200);
  const DiscriminatorStats last = update_discriminator(disc, p, adam, nz, ex, pol, pol, rng, ws);
  EXPECT_GT(last.loss.accuracy_expert, 0.95);
  EXPECT_GT(last.loss.accuracy_policy, 0.95);
  EXPECT_GT(last.loss.d_expert, 0.7);
  EXPECT_LT(last.loss.d_policy, 0.3);
}

}  // namespace
}  // namespace exo::rl
