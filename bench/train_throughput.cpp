// End-to-end environment steps/s of exo-train's loop (GAIL + PPO on ExoEnv, the patient with exo torques) at the
// paper profile's settings, against this machine's floor measured in the same run:
//   - the GEMM peak (Eigen float 1024³, one GEMM per thread, 1 and 2 threads),
//   - the full model's derivative evaluation (realize Position → Acceleration) and the evaluations per env step,
//   - per env step: simulation = evaluations × derivative cost / threads, inference = the actor and critic's
//     forward FLOPs / the 2-thread peak, PPO = its FLOPs per sample × epochs / the 2-thread peak.
// The measured side is the trainer's own phase split (log.csv time/sim_s, inference_s, disc_s, ppo_s) over the
// iterations after the first; the floor ratio is floor / measured. With --load it trains once more beside a nice-15
// CPU-bound process and prints the rate it keeps. The expert data is a healthy reflex rollout recorded at 100 Hz.
//   bench_train_throughput [--envs N] [--threads T] [--n-steps S] [--iterations I] [--hidden H] [--epochs E]
//                          [--integrator NAME] [--fixed-step H] [--load]
// Defaults: the paper profile's 8 envs on 2 threads, 1024 steps, 5 epochs, minibatch 512, 512×512 networks;
// 4 iterations. Prints figures; not a test.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "core/cli.h"
#include "env/exo_env.h"
#include "floor.h"
#include "gait/closed_loop.h"
#include "io/yaml.h"
#include "rl/trainer.h"
#include "sim/sim.h"
#include "study/episodes.h"
#include "study/training.h"

using namespace exo;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/* each subject of pipeline.yaml under its own committed gains, as the pipeline's train stage runs the patient */
std::unique_ptr<study::Subject> load(const std::string& subject, const sim::SimOptions& sim_options) {
  const std::string dir = EXO_SOURCE_DIR;
  return study::load_subject(io::load_yaml_file(dir + "/pipeline.yaml"), dir, subject,
                             dir + "/data/params/" + subject + "_tuned.par", sim_options);
}

}  // namespace

/* the trainer's phase seconds per env step, summed over the iterations after the first (the first warms caches and
   allocates) */
struct Phases {
  double sim = 0, inference = 0, disc = 0, ppo = 0;
  double total() const { return sim + inference + disc + ppo; }
};

Phases train_once(const rl::TrainerOptions& to, rl::VecEnv& venv, const rl::ExpertData& expert) {
  rl::Trainer tr(to, venv, &expert);
  Phases p;
  double steps = 0;
  tr.train([&](const rl::Progress& pr, const rl::LogRow& row) {
    if (pr.iteration > 1) {
      p.sim += row.at("time/sim_s");
      p.inference += row.at("time/inference_s");
      p.disc += row.at("time/disc_s");
      p.ppo += row.at("time/ppo_s");
      steps += static_cast<double>(to.ppo.n_steps) * venv.size();
    }
    return true;
  });
  p.sim /= steps;
  p.inference /= steps;
  p.disc /= steps;
  p.ppo /= steps;
  return p;
}

/* a CPU-bound process at nice 15 beside the bench (the "graceful under load" probe); kill it with SIGKILL */
pid_t start_spinner() {
  const pid_t pid = fork();
  if (pid == 0) {
    setpriority(PRIO_PROCESS, 0, 15);
    volatile unsigned long x = 0;
    for (;;) x = x + 1;
  }
  return pid;
}

constexpr const char* kUsage =
    "bench_train_throughput: end-to-end env steps/s of the GAIL + PPO loop, split into simulation, inference and\n"
    "updates.\n"
    "usage: bench_train_throughput [--envs N] [--threads T] [--n-steps S] [--iterations I] [--hidden H]\n"
    "                              [--epochs E] [--integrator NAME] [--fixed-step H] [--load]\n";

int run(int argc, char** argv) {
  int envs = 8, threads = 2, n_steps = 1024, iterations = 4, hidden = 512, epochs = 5;
  bool under_load = false;
  sim::SimOptions sim_options;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--help" || k == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (k == "--load") {
      under_load = true;
      continue;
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

  /* the floor's inputs: GEMM peak, the full model's derivative cost, evaluations per env step */
  const double peak1 = bench::gemm_gflops(1024, 1024, 1024, 1, 5) * 1e9;
  const double peak2 = bench::gemm_gflops(1024, 1024, 1024, 2, 5) * 1e9;
  double deriv_s = 1e9;
  {
    sim::SimData d(*patient->model);
    sim::reset(d, sim::make_pose(patient->spec, patient->init));
    double sink = 0;
    for (int rep = 0; rep < 5; ++rep) {
      const auto t0 = Clock::now();
      for (int i = 0; i < 5000; ++i) sink += sim::evaluate_derivatives(d);
      deriv_s = std::min(deriv_s, since(t0) / 5000);
    }
    if (sink == 12345.678) std::puts("");  // keeps the evaluations
  }
  /* simulation alone: the VecEnv stepped with Gaussian-sized random actions, counting derivative evaluations */
  auto sim_env = make_venv();
  sim_env->reset();
  Rng rng(3);
  Eigen::MatrixXd act(4, envs);
  double evaluations = 0, counted = 0;  // over env steps that did not end an episode (a reset zeroes the count)
  auto evals = [&](int e) {
    return static_cast<double>(
        dynamic_cast<const env::ExoEnv&>(sim_env->env(e)).walker().sim_data().num_evaluations());
  };
  const auto t0 = Clock::now();
  for (int t = 0; t < 256; ++t) {
    for (int i = 0; i < act.size(); ++i) act.data()[i] = 0.5 * rng.normal();
    std::vector<double> before(static_cast<std::size_t>(envs));
    for (int e = 0; e < envs; ++e) before[static_cast<std::size_t>(e)] = evals(e);
    const rl::VecStep& st = sim_env->step(act);
    for (int e = 0; e < envs; ++e)
      if (!st.terminated[e] && !st.truncated[e]) {
        evaluations += evals(e) - before[static_cast<std::size_t>(e)];
        ++counted;
      }
  }
  const double sim_alone = since(t0) / (256.0 * envs);
  const double evals_per_step = evaluations / std::max(1.0, counted);

  rl::PolicyOptions po;
  po.observation_size = sim_env->observation_size();
  po.action_size = sim_env->action_size();
  po.actor_hidden = po.critic_hidden = {hidden, hidden};
  const double floor_sim = evals_per_step * deriv_s / std::min(threads, envs);
  const double floor_inf = bench::forward_flops_per_sample(po) / (threads > 1 ? peak2 : peak1);
  const double floor_ppo = bench::ppo_flops_per_sample(po) * epochs / (threads > 1 ? peak2 : peak1);
  const double floor = floor_sim + floor_inf + floor_ppo;

  auto venv = make_venv();
  const Phases m = train_once(to, *venv, expert);
  std::printf("bench_train_throughput: %d envs on %d threads, n_steps %d, %d iterations (the first not timed), "
              "hidden %d×%d, %d epochs, minibatch 512, integrator %s\n",
              envs, threads, n_steps, iterations, hidden, hidden, epochs, sim::to_string(sim_options.integrator));
  std::printf("floor inputs: GEMM peak %.1f GFLOP/s on 1 thread, %.1f on 2; full-model derivative %.2f us; "
              "%.2f evaluations per env step\n",
              peak1 * 1e-9, peak2 * 1e-9, deriv_s * 1e6, evals_per_step);
  std::printf("%-14s %12s %12s %8s\n", "per env step", "measured us", "floor us", "ratio");
  auto line = [](const char* name, double meas, double fl) {
    std::printf("%-14s %12.1f %12.1f %8s\n", name, meas * 1e6, fl * 1e6,
                fl > 0 ? std::to_string(fl / meas).substr(0, 4).c_str() : "-");
  };
  line("simulation", m.sim, floor_sim);
  line("inference", m.inference, floor_inf);
  line("discriminator", m.disc, 0);
  line("PPO update", m.ppo, floor_ppo);
  line("total", m.total(), floor);
  std::printf("training's floor ratio: %.2f   (%.0f env steps/s; a 3e7-step run in %.1f min, the floor's %.1f min)\n",
              floor / m.total(), 1 / m.total(), 3e7 * m.total() / 60, 3e7 * floor / 60);
  std::printf("VecEnv::step alone (random actions, no policy): %.1f us per env step\n", sim_alone * 1e6);
  if (under_load) {
    const pid_t spinner = start_spinner();
    auto venv2 = make_venv();
    const Phases l = train_once(to, *venv2, expert);
    kill(spinner, SIGKILL);
    waitpid(spinner, nullptr, 0);
    std::printf("beside one nice-15 CPU-bound process: %.0f env steps/s, %.2f of the idle rate (sim %.1f, inference "
                "%.1f, PPO %.1f us per env step)\n",
                1 / l.total(), m.total() / l.total(), l.sim * 1e6, l.inference * 1e6, l.ppo * 1e6);
  }
  return 0;
}

int main(int argc, char** argv) {
  return cli::run_main("bench_train_throughput", [&] { return run(argc, argv); });
}
