#include "rl/policy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace exo::rl {
namespace {

using Md = Eigen::MatrixXd;
using Vd = Eigen::VectorXd;
constexpr double kH = 1e-6;

TEST(Gaussian, LogProbMatchesClosedFormAndIntegratesToEntropy) {
  Md a(2, 1), m(2, 1);
  a << 0.3, -1.0;
  m << 0.1, 0.5;
  Vd ls(2);
  ls << std::log(0.5), std::log(2.0);
  const double expect = -0.5 * (std::pow(0.2 / 0.5, 2) + std::pow(1.5 / 2.0, 2)) - std::log(0.5) - std::log(2.0) -
                        std::log(2 * std::numbers::pi);
  EXPECT_NEAR(gaussian_log_prob<double>(a, m, ls)(0), expect, 1e-14);
  /* entropy = −E[log π]: Monte Carlo with a seeded generator, 2e5 samples → ~3e-3 standard error */
  Rng rng(4);
  const int n = 200000;
  Md s(2, n);
  for (int j = 0; j < n; ++j) s.col(j) << 0.1 + 0.5 * rng.normal(), 0.5 + 2.0 * rng.normal();
  const double mc = -gaussian_log_prob<double>(s, m.replicate(1, n), ls).mean();
  EXPECT_NEAR(mc, gaussian_entropy<double>(ls), 0.02);
  EXPECT_NEAR(gaussian_entropy<double>(ls), std::log(0.5) + std::log(2.0) + std::log(2 * std::numbers::pi * std::numbers::e),
              1e-14);
}

TEST(Gaussian, GradientsOfLogProbAndEntropyMatchFiniteDifferences) {
  Md a(3, 1), m(3, 1);
  a << 0.3, -1.0, 2.0;
  m << 0.1, 0.5, 1.2;
  Vd ls(3);
  ls << -0.4, 0.2, 0.7;
  const Vd sigma = ls.array().exp();
  const Vd z = (a - m).array() / sigma.array();
  for (int i = 0; i < 3; ++i) {
    Md mp = m, mm = m;
    mp(i) += kH;
    mm(i) -= kH;
    const double fd_m = (gaussian_log_prob<double>(a, mp, ls)(0) - gaussian_log_prob<double>(a, mm, ls)(0)) / (2 * kH);
    EXPECT_NEAR(fd_m, z[i] / sigma[i], 1e-7);  // ∂/∂μ = z/σ (used by the PPO loss)
    Vd lp = ls, lm = ls;
    lp[i] += kH;
    lm[i] -= kH;
    const double fd_s = (gaussian_log_prob<double>(a, m, lp)(0) - gaussian_log_prob<double>(a, m, lm)(0)) / (2 * kH);
    EXPECT_NEAR(fd_s, z[i] * z[i] - 1.0, 1e-7);  // ∂/∂ log σ = z² − 1
    EXPECT_NEAR((gaussian_entropy<double>(lp) - gaussian_entropy<double>(lm)) / (2 * kH), 1.0, 1e-7);
  }
}

TEST(ActorCritic, InitSetsLogStdAndSmallActorOutput) {
  PolicyOptions o;
  o.observation_size = 18;
  o.action_size = 4;
  o.initial_std = 0.3;
  ActorCritic<float> ac(o);
  EXPECT_EQ(ac.num_params(), (18 * 512 + 512 + 512 * 512 + 512 + 512 * 4 + 4) + 4 + (18 * 512 + 512 + 512 * 512 + 512 + 512 + 1));
  Eigen::VectorXf p(ac.num_params());
  Rng rng(1);
  ac.init(p.data(), rng);
  EXPECT_NEAR(ac.log_std(p.data())[2], std::log(0.3f), 1e-7);
  Eigen::MatrixXf x = Eigen::MatrixXf::Ones(18, 3);
  ActorCritic<float>::Workspace ws;
  EXPECT_LT(ac.mean_action(p.data(), x, ws).cwiseAbs().maxCoeff(), 0.1f);  // output gain 0.01
  EXPECT_EQ(ac.value(p.data(), x, ws).cols(), 3);
}

TEST(PolicyOptions, ValidateRejectsBadSizes) {
  PolicyOptions o;
  EXPECT_TRUE(o.validate().has_value());
  o.observation_size = 2;
  o.action_size = 1;
  EXPECT_FALSE(o.validate().has_value());
  o.initial_std = 0;
  EXPECT_TRUE(o.validate().has_value());
}

}  // namespace
}  // namespace exo::rl
