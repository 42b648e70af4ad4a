// What the learning machinery could cost on this CPU at best, shared by bench_rl_throughput and
// bench_train_throughput: the measured GEMM peak (Eigen float, one GEMM per thread, summed) and the FLOP
// counts of the actor-critic's forward pass and of one PPO epoch per sample. Header-only; benches only.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <thread>
#include <vector>

#include "rl/policy.h"

namespace exo::bench {

/* GFLOP/s of Eigen's float GEMM C = A·B (m×k by k×n), best of `reps` after one warm-up; `threads` threads run
   their own GEMM at once and the figure is their sum (what the worker pool's chunks can reach together) */
inline double gemm_gflops(int m, int k, int n, int threads, int reps) {
  using Clock = std::chrono::steady_clock;
  auto one = [&](int seed) {
    Eigen::MatrixXf a = Eigen::MatrixXf::Random(m, k), b = Eigen::MatrixXf::Random(k, n), c(m, n);
    double best = 1e30;
    for (int r = 0; r < reps + 1; ++r) {
      const auto t0 = Clock::now();
      c.noalias() = a * b;
      const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
      if (r > 0) best = std::min(best, dt);  // the first is the warm-up
      a(0, 0) += 1e-3f * c(seed % m, 0);
    }
    return 2.0 * m * k * n / best * 1e-9;
  };
  std::vector<double> g(static_cast<std::size_t>(threads));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back([&, t] { g[static_cast<std::size_t>(t)] = one(t); });
  g[0] = one(0);
  for (auto& t : pool) t.join();
  double sum = 0;
  for (double x : g) sum += x;
  return sum;
}

/* the layer widths of the actor (observation → action) and the critic (observation → 1) */
inline std::vector<std::vector<int>> actor_critic_widths(const rl::PolicyOptions& po) {
  std::vector<int> actor{po.observation_size}, critic{po.observation_size};
  for (int h : po.actor_hidden) actor.push_back(h);
  for (int h : po.critic_hidden) critic.push_back(h);
  actor.push_back(po.action_size);
  critic.push_back(1);
  return {actor, critic};
}

/* FLOPs of one sample through the actor and the critic's forward passes (2·in·out per layer): what the rollout
   evaluates per env step */
inline double forward_flops_per_sample(const rl::PolicyOptions& po) {
  double f = 0;
  for (const auto& sizes : actor_critic_widths(po))
    for (std::size_t l = 0; l + 1 < sizes.size(); ++l) f += 2.0 * sizes[l] * sizes[l + 1];
  return f;
}

/* FLOPs of one sample through one PPO epoch: actor and critic, forward (2·in·out per layer), the weight gradient
   (2·in·out) and the input gradient (2·in·out, every layer but the first); activations, losses and Adam are left
   out (they are not GEMM work) */
inline double ppo_flops_per_sample(const rl::PolicyOptions& po) {
  double f = 0;
  for (const auto& sizes : actor_critic_widths(po))
    for (std::size_t l = 0; l + 1 < sizes.size(); ++l) {
      const double mac = static_cast<double>(sizes[l]) * sizes[l + 1];
      f += 2 * mac + 2 * mac + (l > 0 ? 2 * mac : 0);
    }
  return f;
}

}  // namespace exo::bench
