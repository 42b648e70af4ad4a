// The same bytes on any machine (docs/architecture.md, "Determinism"): training results depend neither on the cache
// sizes Eigen detects (they set its GEMM blocking, hence the summation order of large products) nor on the number
// of worker threads (the PPO gradient is summed over fixed chunks in a fixed order).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <cstring>
#include <memory>
#include <vector>

#include "core/eigen_blocking.h"
#include "rl/mlp.h"
#include "rl/ppo.h"
#include "rl/toy_envs.h"
#include "rl/trainer.h"

namespace exo::rl {
namespace {

/* cache sizes two machines could report. Float GEMM on AVX2 (mr 24, nr 4) blocks the depth at
   kc = ((l1 − 384) / 112) & ~7: 64 with the small L1, 1160 with the large one, 432 with the pinned 48 KiB */
struct CacheSetting {
  std::ptrdiff_t l1, l2, l3;
};
constexpr CacheSetting kSmallCaches{8 * 1024, 64 * 1024, 1024 * 1024};
constexpr CacheSetting kLargeCaches{128 * 1024, 4 * 1024 * 1024, 64 * 1024 * 1024};

/* Eigen's cache sizes as if the machine had detected `s`; the previous sizes come back at scope exit */
class ForcedCacheSizes {
 public:
  explicit ForcedCacheSizes(CacheSetting s)
      : l1_(Eigen::l1CacheSize()), l2_(Eigen::l2CacheSize()), l3_(Eigen::l3CacheSize()) {
    Eigen::setCpuCacheSizes(s.l1, s.l2, s.l3);
  }
  ~ForcedCacheSizes() { Eigen::setCpuCacheSizes(l1_, l2_, l3_); }
  ForcedCacheSizes(const ForcedCacheSizes&) = delete;
  ForcedCacheSizes& operator=(const ForcedCacheSizes&) = delete;

 private:
  std::ptrdiff_t l1_, l2_, l3_;
};

/* the bytes of any number of dense Eigen objects, concatenated */
template <class... M>
std::vector<unsigned char> bytes_of(const M&... m) {
  std::vector<unsigned char> out;
  auto append = [&](const auto& x) {
    const auto* p = reinterpret_cast<const unsigned char*>(x.data());
    out.insert(out.end(), p, p + x.size() * sizeof(*x.data()));
  };
  (append(m), ...);
  return out;
}

std::vector<unsigned char> bytes_of_row(const LogRow& r) {
  std::vector<unsigned char> out;
  for (size_t i = 0; i < r.names.size(); ++i) {
    if (r.names[i].rfind("time/", 0) == 0) continue;  // wall-clock columns
    const auto* p = reinterpret_cast<const unsigned char*>(&r.values[i]);
    out.insert(out.end(), p, p + sizeof(double));
  }
  return out;
}

TEST(EigenBlocking, PinSetsTheSameCacheSizesWhateverWasDetected) {
  for (const CacheSetting s : {kSmallCaches, kLargeCaches}) {
    ForcedCacheSizes forced(s);
    ASSERT_EQ(Eigen::l1CacheSize(), s.l1);
    pin_eigen_cache_sizes();
    EXPECT_EQ(Eigen::l1CacheSize(), kEigenL1CacheBytes);
    EXPECT_EQ(Eigen::l2CacheSize(), kEigenL2CacheBytes);
    EXPECT_EQ(Eigen::l3CacheSize(), kEigenL3CacheBytes);
  }
}

/* forward, backward and the double-backprop passes of an MLP whose products all have inner dimensions above the
   small setting's kc (300 inputs, 256 hidden, batches of 100) */
template <typename T>
std::vector<unsigned char> mlp_pass_bytes() {
  MlpOptions mo;
  mo.sizes = {300, 256, 1};
  const Mlp<T> net(mo);
  using Matrix = typename Mlp<T>::Matrix;
  using Vector = typename Mlp<T>::Vector;
  Vector params(net.num_params());
  Rng rng(7);
  net.init_orthogonal(params.data(), rng);
  Matrix X(300, 100);
  for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = static_cast<T>(rng.normal());
  typename Mlp<T>::Workspace ws;
  const Matrix Y = net.forward(params.data(), X, ws);
  const Matrix dY = Matrix::Constant(1, 100, T(0.01));
  Vector grad = Vector::Zero(net.num_params());
  Matrix dX;
  net.backward(params.data(), ws, dY, grad.data(), &dX);
  Matrix G;
  net.input_gradient(params.data(), ws, G);
  net.input_gradient_backward(params.data(), ws, G, grad.data());
  return bytes_of(params, Y, grad, dX, G);
}

TEST(EigenBlocking, MlpPassesGiveTheSameBytesUnderAnyDetectedCacheSizes) {
  std::vector<unsigned char> small_f, large_f, small_d, large_d;
  {
    ForcedCacheSizes forced(kSmallCaches);
    small_f = mlp_pass_bytes<float>();
    small_d = mlp_pass_bytes<double>();
  }
  {
    ForcedCacheSizes forced(kLargeCaches);
    large_f = mlp_pass_bytes<float>();
    large_d = mlp_pass_bytes<double>();
  }
  EXPECT_TRUE(small_f == large_f) << "float MLP passes depend on the detected cache sizes";
  EXPECT_TRUE(small_d == large_d) << "double MLP passes depend on the detected cache sizes";
}

std::vector<std::unique_ptr<Env>> point_masses(int n) {
  PointMassOptions o;
  o.horizon = 30;  // episodes end inside the rollout
  std::vector<std::unique_ptr<Env>> v;
  for (int i = 0; i < n; ++i) v.push_back(std::make_unique<PointMassEnv>(o));
  return v;
}

/* a scripted expert's transitions for the discriminator */
ExpertData pd_expert() {
  ExpertData ex;
  std::vector<std::vector<double>> s, sn;
  for (int ep = 0; ep < 6; ++ep) {
    PointMassEnv env;
    std::vector<double> o = env.reset(4000 + ep);
    for (;;) {
      const std::array<double, 2> a = PointMassEnv::pd_action(o, {0.5, -0.3});
      const StepResult r = env.step(std::vector<double>{a[0], a[1]});
      s.push_back(o);
      sn.push_back(r.observation);
      o = r.observation;
      if (r.terminated || r.truncated) break;
    }
  }
  ex.observations.resize(4, static_cast<Eigen::Index>(s.size()));
  ex.next_observations.resize(4, static_cast<Eigen::Index>(s.size()));
  for (size_t i = 0; i < s.size(); ++i)
    for (int k = 0; k < 4; ++k) {
      ex.observations(k, static_cast<Eigen::Index>(i)) = s[i][k];
      ex.next_observations(k, static_cast<Eigen::Index>(i)) = sn[i][k];
    }
  return ex;
}

/* GAIL + PPO with hidden layers wider than the small setting's kc; 3 envs × 64 steps = 192 samples in minibatches
   of 160 (several gradient chunks, a ragged last one; a ragged tail of the rollout too) */
TrainerOptions gail_options(int threads) {
  TrainerOptions o;
  o.seed = 5;
  o.threads = threads;
  o.policy.actor_hidden = {96, 80};
  o.policy.critic_hidden = {96};
  o.ppo.n_steps = 64;
  o.ppo.minibatch_size = 160;
  o.ppo.n_epochs = 2;
  o.ppo.clip_per_network = true;
  o.total_steps = 3 * 192;
  o.gail.enabled = true;
  o.gail.discriminator.hidden = {72, 72};
  o.gail.discriminator.batch_size = 100;
  o.gail.discriminator.updates_per_iteration = 2;
  o.gail.discriminator.input = DiscriminatorInput::kTransition;
  o.reward_weights = {{"disc", 1.0}, {"distance", 0.5}};
  o.normalize_rewards = true;
  return o;
}

/* the bytes of every log row and the final networks of a short GAIL run */
std::vector<unsigned char> training_bytes(int threads, int env_threads) {
  const ExpertData ex = pd_expert();
  VecEnv venv(point_masses(3), 17, env_threads);
  Trainer tr(gail_options(threads), venv, &ex);
  std::vector<unsigned char> out;
  tr.train([&](const Progress&, const LogRow& row) {
    const std::vector<unsigned char> b = bytes_of_row(row);
    out.insert(out.end(), b.begin(), b.end());
    return true;
  });
  EXPECT_EQ(tr.iteration(), 3);
  const std::vector<unsigned char> nets =
      bytes_of(tr.policy_params(), tr.discriminator_params(), tr.observation_normalizer().mean);
  out.insert(out.end(), nets.begin(), nets.end());
  return out;
}

TEST(EigenBlocking, TrainingGivesTheSameBytesUnderAnyDetectedCacheSizes) {
  std::vector<unsigned char> small, large;
  {
    ForcedCacheSizes forced(kSmallCaches);
    small = training_bytes(2, 2);
  }
  {
    ForcedCacheSizes forced(kLargeCaches);
    large = training_bytes(2, 2);
  }
  ASSERT_FALSE(small.empty());
  EXPECT_TRUE(small == large) << "training depends on the detected cache sizes";
}

TEST(ThreadCount, TrainingGivesTheSameBytesForOneTwoAndThreeThreads) {
  const std::vector<unsigned char> one = training_bytes(1, 1);
  ASSERT_FALSE(one.empty());
  EXPECT_TRUE(training_bytes(2, 2) == one) << "2 threads differ from 1";
  EXPECT_TRUE(training_bytes(3, 1) == one) << "3 threads differ from 1";
}

}  // namespace
}  // namespace exo::rl
