// End-to-end environment steps/s of exo-train's loop (GAIL + PPO on ExoEnv, the patient with exo
// torques) split into simulation (VecEnv::step: Walker + Simbody + reflex controller), inference
// (normaliser + actor mean + critic value per step, as collect_rollout does) and updates (the rest
// of an iteration: discriminator fit, relabelling, GAE, PPO epochs). The expert data is a healthy
// reflex rollout recorded at 100 Hz.
//   bench_train_throughput [--envs N] [--threads T] [--n-steps S] [--iterations I] [--hidden H]
//   [--epochs E]
//                          [--integrator NAME] [--fixed-step H]   (pipeline.yaml model.simulation;
//                          default: its default)
// Defaults: 8 envs on 2 threads, n_steps 256, 3 iterations, the paper's 512×512 networks, 10
// epochs, minibatch 512. Prints figures; not a test.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "env/exo_env.h"
#include "gait/closed_loop.h"
#include "core/cli.h"
#include "io/yaml.h"
#include "rl/trainer.h"
#include "study/episodes.h"
#include "study/training.h"

using namespace exo;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/* CPU time of the whole process (all threads) [s]: on a shared, loaded machine wall time says
   little, CPU time per step is what the loop costs */
double cpu_s() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/* each subject of pipeline.yaml under its own committed gains, as the pipeline's train stage runs the patient */
std::unique_ptr<study::Subject> load(const std::string& subject, const sim::SimOptions& sim_options) {
  const std::string dir = EXO_SOURCE_DIR;
  return study::load_subject(io::load_yaml_file(dir + "/pipeline.yaml"), dir, subject,
                             dir + "/data/params/" + subject + "_tuned.par", sim_options);
}

}  // namespace

constexpr const char* kUsage =
    "bench_train_throughput: end-to-end env steps/s of the GAIL + PPO loop, split into simulation, inference and\n"
    "updates.\n"
    "usage: bench_train_throughput [--envs N] [--threads T] [--n-steps S] [--iterations I] [--hidden H]\n"
    "                              [--epochs E] [--integrator NAME] [--fixed-step H]\n";

int run(int argc, char** argv) {
  int envs = 8, threads = 2, n_steps = 256, iterations = 3, hidden = 512, epochs = 10;
  sim::SimOptions sim_options;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--help" || k == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (i + 1 >= argc) throw InputError(k, std::string("expected a value\n") + kUsage);
    const std::string v = argv[++i];
    if (k == "--integrator") {
      const auto kind = sim::find_integrator_kind(v);
      if (!kind) throw InputError(k, "expected " + sim::integrator_kind_names() + ", got \"" + v + "\"");
      sim_options.integrator = *kind;
    } else if (k == "--fixed-step") {
      sim_options.fixed_step = cli::parse_number(k, v);
    } else {
      int* target = k == "--envs"         ? &envs
                    : k == "--threads"    ? &threads
                    : k == "--n-steps"    ? &n_steps
                    : k == "--iterations" ? &iterations
                    : k == "--hidden"     ? &hidden
                    : k == "--epochs"     ? &epochs
                                          : nullptr;
      if (!target) throw InputError(k, std::string("unknown option\n") + kUsage);
      *target = cli::parse_int(k, v);
      if (*target < 1) throw InputError(k, "expected at least 1, got " + v);
    }
  }
  if (const auto e = sim_options.validate()) throw InputError("options", *e);
  const auto healthy = load("healthy", sim_options), patient = load("patient", sim_options);
  /* expert: 10 s of the healthy reflex gait at 100 Hz */
  gait::RolloutOptions ro;
  ro.duration = 10;
  ro.record_every = 2;
  const gait::RolloutResult ex =
      gait::rollout(*healthy->model, healthy->controller, healthy->gains, healthy->init, ro);
  const rl::ExpertData expert =
      study::make_expert_data({ex.trajectory}, 0.01, "bench expert");
  env::ExoEnvOptions eo;
  auto make_venv = [&] { return std::make_unique<rl::VecEnv>(study::make_envs(*patient, eo, envs), 11, threads); };

  rl::TrainerOptions to;
  to.seed = 5;
  to.threads = threads;
  to.total_steps = static_cast<std::int64_t>(iterations) * n_steps * envs;
  to.policy.actor_hidden = {hidden, hidden};
  to.policy.critic_hidden = {hidden, hidden};
  to.ppo.n_steps = n_steps;
  to.ppo.n_epochs = epochs;
  to.ppo.minibatch_size = 512;
  to.gail.enabled = true;
  to.gail.discriminator.hidden = {64, 64};
  to.gail.discriminator.batch_size = 256;
  to.reward_weights = {{"velocity", 10}, {"grf", -3}, {"limit", -0.1}, {"disc", 10}};

  /* simulation alone: the VecEnv stepped with the same Gaussian-sized random actions */
  auto sim_env = make_venv();
  sim_env->reset();
  Rng rng(3);
  Eigen::MatrixXd act(4, envs);
  const int sim_steps = n_steps;
  auto t0 = Clock::now();
  double c0 = cpu_s();
  for (int t = 0; t < sim_steps; ++t) {
    for (int i = 0; i < act.size(); ++i) act.data()[i] = 0.5 * rng.normal();
    sim_env->step(act);
  }
  const double sim_s = since(t0) / (static_cast<double>(sim_steps) * envs);
  const double sim_cpu = (cpu_s() - c0) / (static_cast<double>(sim_steps) * envs);

  /* the whole loop */
  auto venv = make_venv();
  rl::Trainer tr(to, *venv, &expert);
  /* inference alone: what collect_rollout evaluates per vector step (normalise, actor mean, critic
   * value) */
  {
    Eigen::MatrixXd obs = venv->observations();
    rl::ActorCritic<float>::Workspace ws;
    rl::RunningNormalizer norm(18);
    Eigen::MatrixXf x;
    const int reps = 2000;
    double sink = 0;
    t0 = Clock::now();
    c0 = cpu_s();
    for (int r = 0; r < reps; ++r) {
      norm.update(obs);
      norm.normalize<float>(obs, x);
      sink += tr.policy().mean_action(tr.policy_params().data(), x, ws)(0, 0);
      sink += tr.policy().value(tr.policy_params().data(), x, ws)(0, 0);
    }
    const double inf_s = since(t0) / (static_cast<double>(reps) * envs);
    const double inf_cpu = (cpu_s() - c0) / (static_cast<double>(reps) * envs);
    t0 = Clock::now();
    c0 = cpu_s();
    tr.train([](const rl::Progress&, const rl::LogRow&) { return true; });
    const double total = since(t0), total_cpu = cpu_s() - c0;
    const double steps = static_cast<double>(tr.steps());
    const double upd_s = std::max(0.0, total / steps - sim_s - inf_s);
    std::printf(
        "bench_train_throughput: %d envs on %d threads, n_steps %d, %d iterations, hidden %d×%d, "
        "%d epochs,"
        " integrator %s (sink %.3g)\n",
        envs, threads, n_steps, iterations, hidden, hidden, epochs,
        sim::to_string(sim_options.integrator), sink);
    std::printf("  end to end      %8.0f env steps/s  (%lld steps in %.2f s)\n", steps / total,
                static_cast<long long>(tr.steps()), total);
    std::printf("  simulation      %8.1f us/step  %5.1f %%  (VecEnv::step alone: %.0f steps/s)\n",
                1e6 * sim_s, 100 * sim_s * steps / total, 1 / sim_s);
    std::printf(
        "  inference       %8.1f us/step  %5.1f %%  (normaliser + actor + critic, batch %d)\n",
        1e6 * inf_s, 100 * inf_s * steps / total, envs);
    std::printf("  updates (rest)  %8.1f us/step  %5.1f %%  (D fit, relabel, GAE, PPO epochs)\n",
                1e6 * upd_s, 100 * upd_s * steps / total);
    std::printf("  projected 3e7 steps: %.1f h (at this wall rate)\n",
                3e7 / (steps / total) / 3600);
    const double cpu_step = total_cpu / steps,
                 upd_cpu = std::max(0.0, cpu_step - sim_cpu - inf_cpu);
    std::printf(
        "  CPU time per step (all threads): total %.1f us = simulation %.1f + inference %.1f + "
        "updates %.1f\n",
        1e6 * cpu_step, 1e6 * sim_cpu, 1e6 * inf_cpu, 1e6 * upd_cpu);
    std::printf(
        "  => on %d otherwise idle cores at most %.0f env steps/s (CPU-bound, perfect scaling)\n",
        threads, threads / cpu_step);
  }
  return 0;
}

int main(int argc, char** argv) {
  return cli::run_main("bench_train_throughput", [&] { return run(argc, argv); });
}
