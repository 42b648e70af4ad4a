// Throughput of the learning machinery at the paper's sizes: PPO update samples/s (actor 18→512→512→4, critic
// 18→512→512→1), discriminator (2×64, WGAN-GP) updates, per-step policy inference, on 1 and 2 threads, and the
// projected update time of a 3e7-step run. The floor: this CPU's measured GEMM peak (Eigen float, 1024³, one GEMM
// per thread) against the update's FLOPs per sample (forward, weight and input gradients of every layer), and the
// ratio floor / measured time. Prints figures; not a test.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include "rl/discriminator.h"
#include "rl/policy.h"
#include "rl/ppo.h"
#include "floor.h"

using namespace exo::rl;
using exo::bench::gemm_gflops;
using exo::bench::ppo_flops_per_sample;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/* CPU time of the calling thread [s]: robust against other processes on a shared machine (1-thread figures) */
double thread_cpu_s() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

struct Rate {
  double wall = 0;  ///< samples per wall second
  double cpu = 0;   ///< samples per CPU second of the calling thread (meaningful for 1 thread)
};

RolloutBuffer random_rollout(int n, exo::Rng& rng) {
  RolloutBuffer b;
  b.resize(n, 1, 18, 4);
  for (int i = 0; i < b.obs.size(); ++i) b.obs.data()[i] = static_cast<float>(rng.normal());
  for (int i = 0; i < b.actions.size(); ++i) b.actions.data()[i] = static_cast<float>(0.5 * rng.normal());
  for (int i = 0; i < n; ++i) {
    b.log_probs[i] = -4.0 + 0.1 * rng.normal();
    b.values[i] = rng.normal();
    b.rewards[i] = rng.normal();
  }
  compute_gae(0.99, 0.95, b);
  return b;
}

/* samples per second of one PPO epoch over n samples (best of `reps` epochs: least disturbed by other load) */
Rate ppo_rate(const ActorCritic<float>& ac, int minibatch, int threads, int n, int reps) {
  exo::Rng rng(1);
  Eigen::VectorXf p(ac.num_params());
  ac.init(p.data(), rng);
  const RolloutBuffer buf = random_rollout(n, rng);
  PpoOptions o;
  o.n_epochs = 1;
  o.minibatch_size = minibatch;
  AdamState<float> adam;
  WorkerPool pool(threads);
  PpoUpdateWorkspace ws;
  update_ppo(ac, p, adam, buf, o, 3e-4, rng, pool, ws);  // warm-up
  std::vector<double> t, c;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    const double c0 = thread_cpu_s();
    update_ppo(ac, p, adam, buf, o, 3e-4, rng, pool, ws);
    t.push_back(seconds_since(t0));
    c.push_back(thread_cpu_s() - c0);
  }
  std::sort(t.begin(), t.end());
  std::sort(c.begin(), c.end());
  const double samples = (n / minibatch) * minibatch;
  return {samples / t.front(), samples / c.front()};
}

/* seconds per discriminator update (batch B expert + B policy, WGAN-GP) */
double disc_update_seconds(int batch, int reps) {
  DiscriminatorOptions o;
  o.batch_size = batch;
  o.updates_per_iteration = reps;
  Discriminator<float> d(18, o);
  exo::Rng rng(2);
  Eigen::VectorXf p(d.num_params());
  d.init(p.data(), rng);
  ExpertData ex;
  ex.observations = Eigen::MatrixXd::Random(18, 4096);
  ex.next_observations = ex.observations;
  const Eigen::MatrixXd pol = Eigen::MatrixXd::Random(18, 4096);
  AdamState<float> adam;
  RunningNormalizer nz(18);
  Discriminator<float>::Workspace ws;
  update_discriminator(d, p, adam, nz, ex, pol, pol, rng, ws);
  const auto t0 = Clock::now();
  update_discriminator(d, p, adam, nz, ex, pol, pol, rng, ws);
  return seconds_since(t0) / reps;
}

/* microseconds per single-observation actor+critic forward; `threads` threads run their own loops concurrently and
   the figure is wall time per step of all threads together */
double inference_us(const ActorCritic<float>& ac, const Eigen::VectorXf& p, int threads, int steps, int batch = 1) {
  auto loop = [&](int seed) {
    ActorCritic<float>::Workspace ws;
    Eigen::MatrixXf x = Eigen::MatrixXf::Random(18, batch) * static_cast<float>(seed + 1);
    float sink = 0;
    for (int s = 0; s < steps; ++s) {
      sink += ac.mean_action(p.data(), x, ws)(0, 0) + ac.value(p.data(), x, ws)(0, 0);
      x(0, 0) = sink * 1e-6f;
    }
    return sink;
  };
  const auto t0 = Clock::now();
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back([&, t] { loop(t); });
  volatile float keep = loop(0);
  (void)keep;
  for (auto& t : pool) t.join();
  return seconds_since(t0) / (static_cast<double>(steps) * threads * batch) * 1e6;
}

}  // namespace

int main(int argc, char** argv) {
  int n = 4096;  // samples per timed epoch
  if (argc > 1) {
    /* a non-number (say "--quick") gave n = 0 through atoi and an empty buffer: update_ppo then read past it */
    char* end = nullptr;
    const long v = std::strtol(argv[1], &end, 10);
    if (argc > 2 || end == argv[1] || *end != '\0' || v < 512 || v > 1 << 24) {
      std::fprintf(stderr, "usage: bench_rl_throughput [SAMPLES]  (samples per timed epoch, 512..16777216; got \"%s\")\n",
                   argv[1]);
      return 2;
    }
    n = static_cast<int>(v);
  }
  PolicyOptions po;
  po.observation_size = 18;
  po.action_size = 4;
  const ActorCritic<float> ac(po);
  std::printf("rl_throughput: actor 18-512-512-4, critic 18-512-512-1 (%d params), float, Eigen %d.%d.%d\n",
              ac.num_params(), EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION);
  std::printf("hardware threads: %u\n", std::thread::hardware_concurrency());
  constexpr double kRunSteps = 3e7;
  constexpr int kEpochs = 5;      // pipeline.yaml training.trainer.ppo.n_epochs
  constexpr int kRollout = 1024;  // n_steps (per env; 8 envs: one discriminator fit per 8192 samples)
  const double flops = ppo_flops_per_sample(po);
  double peak[3] = {0, 0, 0};
  std::printf("\nGEMM peak (Eigen float, C = A·B, best of 5; 2 threads: one GEMM each, summed):\n");
  for (int th : {1, 2}) {
    peak[th] = gemm_gflops(1024, 1024, 1024, th, 5);
    std::printf("  1024^3, %d thread%s: %.1f GFLOP/s\n", th, th > 1 ? "s" : "", peak[th]);
  }
  for (int th : {1, 2}) {
    std::printf("  the update's shape 512x512 by a 128-sample chunk, %d thread%s: %.1f GFLOP/s\n", th, th > 1 ? "s" : "",
                gemm_gflops(512, 512, 128, th, 50));
  }
  std::printf("PPO update FLOPs per sample per epoch (fwd + weight grad + input grad, actor + critic): %.3f MFLOP\n",
              flops * 1e-6);
  const int disc_updates = DiscriminatorOptions{}.updates_per_iteration;
  const double t_disc = disc_update_seconds(DiscriminatorOptions{}.batch_size, 200);
  std::printf("discriminator 18-64-64-1, WGAN-GP, batch 128+128: %.3f ms/update (%.0f samples/s)\n", t_disc * 1e3,
              256 / t_disc);
  const double disc_run_s = kRunSteps / (8.0 * kRollout) * disc_updates * t_disc;
  std::printf("\nPPO update (fwd+bwd actor+critic + Adam), samples/s per epoch pass:\n");
  std::printf("%10s %8s %16s %22s %18s %16s\n", "minibatch", "threads", "samples/s wall", "3e7-step run [h] wall",
              "floor/measured", "1-thr CPU-time");
  for (int mb : {64, 256, 512}) {
    for (int th : {1, 2}) {
      const Rate rate = ppo_rate(ac, mb, th, n, 5);
      const double hours = (kRunSteps * kEpochs / rate.wall + disc_run_s) / 3600.0;
      std::printf("%10d %8d %16.0f %22.2f  floor ratio %.2f", mb, th, rate.wall, hours, rate.wall * flops / (peak[th] * 1e9));
      if (th == 1) std::printf(" %10.0f (%.2f h)", rate.cpu, (kRunSteps * kEpochs / rate.cpu + disc_run_s) / 3600.0);
      std::printf("%s\n", hours <= 2.5 ? "" : "  [wall > 2.5 h budget]");
    }
  }
  std::printf("(projection: 3e7 steps x %d epochs / rate + %d D updates per %d-step iteration of 8 envs = %.2f h of D;\n"
              " floor ratio = (FLOPs per sample / GEMM peak on as many threads) / measured seconds per sample)\n",
              kEpochs, disc_updates, kRollout, disc_run_s / 3600.0);
  exo::Rng rng(3);
  Eigen::VectorXf p(ac.num_params());
  ac.init(p.data(), rng);
  std::printf("\npolicy inference per env step (actor+critic forward; wall time per env step):\n");
  for (int th : {1, 2}) {
    const double us = inference_us(ac, p, th, 20000);
    std::printf("  batch 1, %d thread%s (each its own env): %.1f us/step (%.0f steps/s)\n", th, th > 1 ? "s" : "", us,
                1e6 / us);
  }
  for (int b : {2, 4, 8, 16}) {
    const double us = inference_us(ac, p, 1, 20000 / b, b);
    std::printf("  batch %d, 1 thread (%d envs per call, as the trainer does): %.1f us/step (%.0f steps/s)\n", b, b, us,
                1e6 / us);
  }
  return 0;
}
