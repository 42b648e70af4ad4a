#include "env/exo_env.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>

#include "io/checkpoint.h"
#include "io/par.h"
#include "io/yaml.h"
#include "rl/env.h"
#include "rl/trainer.h"
#include "testing/scratch_dir.h"

namespace exo::env {
namespace {

struct Setup {
  model::ModelSpec spec;
  std::unique_ptr<sim::Model> model;
  control::ControllerSpec ctrl;
  control::ReflexGains gains;
  model::InitialState init;

  Setup() {
    spec = model::make_model_spec(io::load_yaml_file(std::string(EXO_SOURCE_DIR) + "/data/models/h0914v3.yaml"));
    model = std::make_unique<sim::Model>(spec);
    ctrl = gait::make_controller(*model);
    std::vector<control::ParamValue> v;
    for (const io::ParEntry& e : io::load_par_file(std::string(EXO_SOURCE_DIR) + "/data/params/healthy_tuned.par"))
      v.push_back({e.name, e.best, e.mark});
    gains = control::make_gains(ctrl.layout, v, "healthy_tuned.par");
    init = *model::find_initial_state(spec, "InitStateH0918Gait10ActA");
  }
  ExoEnv make(const ExoEnvOptions& o = {}) const { return ExoEnv(*model, ctrl, gains, init, o); }
};

const Setup& setup() {
  static const Setup s;
  return s;
}

TEST(ExoEnv, ObservationIsDesignOrderWithPelvisTxZeroed) {
  ExoEnv env = setup().make();
  EXPECT_EQ(env.observation_size(), 18);
  EXPECT_EQ(env.action_size(), 4);
  std::vector<double> obs = env.reset(1);
  const std::array<double, 4> zero{};
  for (int k = 0; k < 30; ++k) obs = env.step(zero).observation;
  const sim::StepOutputs& out = env.walker().outputs();
  EXPECT_GT(std::abs(out.observation[1]), 0.05);  // the model has walked forward ...
  EXPECT_EQ(obs[1], 0.0);                         // ... but pelvis_tx's value is zeroed
  for (int i = 0; i < 18; ++i)
    if (i != 1) {
      EXPECT_EQ(obs[i], out.observation[i]) << i;
    }
  EXPECT_GT(obs[10], 0.5);  // the forward pelvis speed is kept
  /* expert observations get the same treatment */
  const double q[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9}, u[9] = {11, 12, 13, 14, 15, 16, 17, 18, 19};
  const auto e = expert_observation(q, u);
  EXPECT_EQ(e[0], 1);
  EXPECT_EQ(e[1], 0);
  EXPECT_EQ(e[8], 9);
  EXPECT_EQ(e[9], 11);
  EXPECT_EQ(e[17], 19);
}

TEST(ExoEnv, ActionsAreClippedAndScaledTo50Nm) {
  ExoEnv env = setup().make();
  env.reset(2);
  const std::array<double, 4> a = {2.0, -0.5, 0.1, -7.0};
  env.step(a);
  const auto& tau = env.walker().outputs().exo_torque;
  EXPECT_DOUBLE_EQ(tau[0], 50.0);
  EXPECT_DOUBLE_EQ(tau[1], -25.0);
  EXPECT_DOUBLE_EQ(tau[2], 5.0);
  EXPECT_DOUBLE_EQ(tau[3], -50.0);
  /* held over the two 5 ms control steps: 10 ms per policy step */
  EXPECT_NEAR(env.walker().outputs().time, 0.01, 1e-12);
}

TEST(ExoEnv, RewardTermsOnHandCheckedStates) {
  ExoEnvOptions o;
  sim::StepOutputs out;
  out.trunk_velocity = {1.0, 0.3, 0};
  out.grf_r = {0, 1000, 0};
  out.grf_l = {100, 500, 0};
  out.limit_torque = {1, -2, 0, 0, 3, 0};
  const double bw = 700;
  auto t = task_reward_terms(out, bw, o);
  EXPECT_NEAR(t[0], std::exp(-0.04), 1e-15);
  EXPECT_NEAR(t[1], std::sqrt(100.0 * 100 + 1500.0 * 1500) / 700 - 1.2, 1e-12);
  EXPECT_NEAR(t[2], 1.0, 1e-15);
  out.trunk_velocity[0] = 1.5;  // above the target: plateau
  out.grf_r = {0, 300, 0};      // below 1.2 BW: no penalty
  out.grf_l = {0, 0, 0};
  t = task_reward_terms(out, bw, o);
  EXPECT_EQ(t[0], 1.0);
  EXPECT_EQ(t[1], 0.0);
  /* the env's own reward is Σ task_weights · terms and the terms reach StepInfo */
  ExoEnvOptions w;
  w.task_weights = {{"velocity", 2.0}, {"limit", -1.0}};
  ExoEnv env = setup().make(w);
  env.reset(3);
  const rl::StepResult r = env.step(std::array<double, 4>{});
  ASSERT_EQ(r.info.reward_terms.size(), 4u);
  EXPECT_EQ(env.reward_term_names(), (std::vector<std::string>{"velocity", "grf", "limit", "sim_failure"}));
  const auto h = task_reward_terms(env.walker().outputs(), setup().model->body_weight(), w);
  EXPECT_EQ(r.info.reward_terms[0], h[0]);
  EXPECT_EQ(r.info.reward_terms[1], h[1]);
  EXPECT_EQ(r.info.reward_terms[2], h[2]);
  EXPECT_EQ(r.info.reward_terms[3], 0.0);
  EXPECT_NEAR(r.reward, 2 * h[0] - h[2], 1e-12);
}

TEST(ExoEnv, TorsoHeightMatchesHandKinematics) {
  ExoEnv env = setup().make();
  env.reset(4);
  const auto& q = env.walker().outputs().observation;
  /* torso COM = back joint (−0.1007, 0.0815) + torso COM (−0.03, 0.32) in the pelvis frame, rotated by the tilt */
  const double x = -0.1307, y = 0.4015;
  EXPECT_NEAR(env.torso_height(), q[2] + x * std::sin(q[0]) + y * std::cos(q[0]), 1e-12);
}

TEST(ExoEnv, TruncationAtTheTimeLimitIsNotATermination) {
  ExoEnvOptions o;
  o.episode_duration = 0.1;
  ExoEnv env = setup().make(o);
  EXPECT_EQ(env.max_steps(), 10);
  env.reset(5);
  for (int k = 1; k <= 10; ++k) {
    const rl::StepResult r = env.step(std::array<double, 4>{});
    EXPECT_FALSE(r.terminated) << k;
    EXPECT_EQ(r.truncated, k == 10) << k;
  }
  EXPECT_FALSE(env.fell());
  EXPECT_EQ(env.end_status(), sim::SimStatus::kOk);
}

TEST(ExoEnv, FallsTerminate) {
  ExoEnvOptions torso;
  torso.torso_min_height = 2.0;  // the torso COM is ~1.35 m high: "fallen" at once
  ExoEnv a = setup().make(torso);
  a.reset(6);
  rl::StepResult r = a.step(std::array<double, 4>{});
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_TRUE(a.fell());
  EXPECT_EQ(a.end_status(), sim::SimStatus::kFell);
  /* the COM criterion: the COM bobs below 99.9 % of its initial height within the first steps of walking */
  sim::SimOptions strict;
  strict.fall_com_fraction = 0.999;  // the one COM criterion: the simulator's
  const sim::Model strict_model(setup().spec, strict);
  ExoEnvOptions com;
  com.torso_min_height = 0;
  ExoEnv b(strict_model, setup().ctrl, setup().gains, setup().init, com);
  b.reset(6);
  int k = 0;
  do {
    r = b.step(std::array<double, 4>{});
    ++k;
  } while (!r.terminated && !r.truncated);
  EXPECT_TRUE(r.terminated);
  EXPECT_LT(k, 1000);
  EXPECT_LT(b.walker().outputs().com_position[1], 0.999 * b.walker().initial_com_height());
  /* the default criteria do not fire on a normal walk */
  ExoEnvOptions d;
  d.episode_duration = 1.0;
  ExoEnv c = setup().make(d);
  c.reset(6);
  for (int i = 0; i < 100; ++i) {
    r = c.step(std::array<double, 4>{});
    ASSERT_FALSE(r.terminated) << i;
  }
  EXPECT_TRUE(r.truncated);
}

TEST(ExoEnv, DeterministicForASeed) {
  ExoEnv a = setup().make(), b = setup().make();
  const std::vector<double> oa = a.reset(42), ob = b.reset(42);
  EXPECT_EQ(oa, ob);
  ExoEnv c = setup().make();
  EXPECT_NE(c.reset(43), oa);  // initial offsets are drawn from the seed
  for (int k = 0; k < 20; ++k) {
    const std::array<double, 4> act = {0.3 * std::sin(k), -0.2, 0.1 * k / 20.0, 0.5};
    const rl::StepResult ra = a.step(act), rb = b.step(act);
    ASSERT_EQ(ra.observation, rb.observation) << k;
    ASSERT_EQ(ra.info.reward_terms, rb.info.reward_terms) << k;
  }
  /* runs in a VecEnv on two threads: the same observations as one environment stepped alone */
  std::vector<std::unique_ptr<rl::Env>> envs;
  envs.push_back(std::make_unique<ExoEnv>(setup().make()));
  envs.push_back(std::make_unique<ExoEnv>(setup().make()));
  rl::VecEnv venv(std::move(envs), 9, 2);
  venv.reset();
  ExoEnv solo = setup().make();
  std::vector<double> o = solo.reset(venv.episode_seed(1, 0));
  Eigen::MatrixXd act = Eigen::MatrixXd::Constant(4, 2, 0.2);
  for (int k = 0; k < 5; ++k) {
    venv.step(act);
    o = solo.step(std::array<double, 4>{0.2, 0.2, 0.2, 0.2}).observation;
  }
  for (int i = 0; i < 18; ++i) EXPECT_EQ(venv.observations()(i, 1), o[i]);
}

TEST(ExoEnv, SimulationFailureEndsTheEpisodeWithAFlag) {
  /* a speed bound just above the initial speeds: the swinging leg soon exceeds it, a "blow-up"
     (kNumericalFailure) for the simulator */
  ExoEnv normal = setup().make();
  const std::vector<double> o0 = normal.reset(8);
  double u0 = 0;
  for (int i = 9; i < 18; ++i) u0 = std::max(u0, std::abs(o0[i]));
  sim::SimOptions so;
  so.max_speed = 1.01 * u0;
  const sim::Model strict(setup().spec, so);
  ExoEnv env(strict, setup().ctrl, setup().gains, setup().init);
  std::vector<double> last = env.reset(8);
  rl::StepResult r;
  int k = 0;
  for (; k < 1000; ++k) {
    r = env.step(std::array<double, 4>{});
    if (r.terminated || r.truncated) break;
    EXPECT_EQ(r.info.reward_terms[3], 0.0);
    last = r.observation;
  }
  ASSERT_LT(k, 1000);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_EQ(r.info.reward_terms[3], 1.0);
  EXPECT_EQ(env.failures(), 1);
  EXPECT_EQ(env.end_status(), sim::SimStatus::kNumericalFailure);
  EXPECT_FALSE(env.fell());
  EXPECT_EQ(r.observation, last);  // the last valid observation, finite
  EXPECT_DEATH(env.step(std::array<double, 4>{}), "episode ended");  // no silent continuation
  env.reset(8);  // a new episode starts cleanly
  EXPECT_EQ(env.steps(), 0);
}

TEST(ExoEnv, OptionsFromConfigRejectUnknownKeys) {
  const Node n = io::parse_yaml("policy_period: 0.02\nepisode_duration: 4\ntorso_min_height: 0.8\n", "t.yaml");
  const ExoEnvOptions o = make_env_options(n);
  EXPECT_EQ(o.policy_period, 0.02);
  EXPECT_EQ(o.episode_duration, 4);
  EXPECT_EQ(o.torso_min_height, 0.8);
  EXPECT_THROW(make_env_options(io::parse_yaml("policy_perod: 0.02\n", "t.yaml")), InputError);
  EXPECT_THROW(make_env_options(io::parse_yaml("episode_duration: -1\n", "t.yaml")), InputError);
  ExoEnvOptions bad;
  bad.policy_period = 0.0075;  // not a multiple of the 5 ms control step
  EXPECT_THROW(setup().make(bad), InputError);
}

/* Everything a step returns, as bytes (for memcmp): observation, reward, reward terms, termination flags. */
void append_step(const rl::StepResult& r, std::vector<double>& out) {
  out.insert(out.end(), r.observation.begin(), r.observation.end());
  out.push_back(r.reward);
  out.insert(out.end(), r.info.reward_terms.begin(), r.info.reward_terms.end());
  out.push_back(r.terminated ? 1.0 : 0.0);
  out.push_back(r.truncated ? 1.0 : 0.0);
}

std::array<double, 4> test_action(int k) {
  return {0.4 * std::sin(0.37 * k), -0.3 + 0.01 * (k % 7), 0.2 * std::cos(0.11 * k), 0.05 * (k % 3)};
}

/* Steps `env` m times from policy step k0 with test_action (resetting with seed 100 + episode at an episode end,
   as VecEnv does) and returns every step's results and the walker's excitations. */
std::vector<double> continue_env(ExoEnv& env, int k0, int m, int* episodes_ended = nullptr) {
  std::vector<double> out;
  for (int k = k0; k < k0 + m; ++k) {
    const rl::StepResult r = env.step(test_action(k));
    append_step(r, out);
    out.insert(out.end(), env.walker().excitations().begin(), env.walker().excitations().end());
    out.push_back(static_cast<double>(env.steps()));
    if (r.terminated || r.truncated) {
      if (episodes_ended) ++*episodes_ended;
      const std::vector<double> o = env.reset(100 + static_cast<std::uint64_t>(k));
      out.insert(out.end(), o.begin(), o.end());
    }
  }
  return out;
}

struct ResumeCase {
  const char* name;
  int k;                    // policy steps before the snapshot
  int m;                    // steps after it
  double episode_duration;  // [s]
  sim::IntegratorKind integrator;
};

class ExoEnvResume : public ::testing::TestWithParam<ResumeCase> {};

TEST_P(ExoEnvResume, RestoredIntoAFreshEnvContinuesBitForBit) {
  const ResumeCase c = GetParam();
  sim::SimOptions so;
  so.integrator = c.integrator;
  const sim::Model model(setup().spec, so);
  ExoEnvOptions o;
  o.episode_duration = c.episode_duration;
  ExoEnv a(model, setup().ctrl, setup().gains, setup().init, o);
  a.reset(31);
  (void)continue_env(a, 0, c.k);
  const std::optional<std::vector<double>> state = a.snapshot_state();
  ASSERT_TRUE(state.has_value()) << "ExoEnv cannot snapshot itself: a resumed run restarts its episodes";
  ExoEnv b(model, setup().ctrl, setup().gains, setup().init, o);  // fresh: never reset
  b.restore_state(*state);
  EXPECT_EQ(b.steps(), a.steps());
  EXPECT_EQ(*b.snapshot_state(), *state);  // the restored env snapshots to the same numbers
  int ended = 0;
  const std::vector<double> ra = continue_env(a, c.k, c.m, &ended), rb = continue_env(b, c.k, c.m);
  ASSERT_EQ(ra.size(), rb.size());
  EXPECT_EQ(std::memcmp(ra.data(), rb.data(), ra.size() * sizeof(double)), 0);
  EXPECT_EQ(a.walker().reflex_state().legs, b.walker().reflex_state().legs);
  EXPECT_EQ(b.walker().integrator_steps(), a.walker().integrator_steps());
  if (c.episode_duration < 1) {
    EXPECT_GE(ended, 1) << "the case should cross an episode end";
  }
  /* a used environment (another episode in progress) restores the same way */
  ExoEnv d(model, setup().ctrl, setup().gains, setup().init, o);
  d.reset(77);
  (void)continue_env(d, 0, 5);
  d.restore_state(*state);
  const std::vector<double> rd = continue_env(d, c.k, c.m);
  ASSERT_EQ(rd.size(), ra.size());
  EXPECT_EQ(std::memcmp(ra.data(), rd.data(), ra.size() * sizeof(double)), 0);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ExoEnvResume,
    ::testing::Values(ResumeCase{"right_after_reset", 0, 40, 10, sim::IntegratorKind::kSemiImplicitEuler},
                      ResumeCase{"mid_episode", 37, 40, 10, sim::IntegratorKind::kSemiImplicitEuler},
                      ResumeCase{"across_an_episode_end", 15, 30, 0.2, sim::IntegratorKind::kSemiImplicitEuler},
                      ResumeCase{"error_controlled_integrator", 23, 30, 10,
                                 sim::IntegratorKind::kSemiExplicitEuler2}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(ExoEnvState, AStateThatDoesNotFitIsAnInputError) {
  ExoEnv a = setup().make();
  a.reset(3);
  (void)continue_env(a, 0, 3);
  const std::vector<double> s = *a.snapshot_state();
  auto restore = [&](const std::vector<double>& v) {
    ExoEnv b = setup().make();
    b.restore_state(v);
  };
  EXPECT_NO_THROW(restore(s));
  EXPECT_THROW(restore(std::vector<double>(s.begin(), s.end() - 1)), InputError);
  std::vector<double> longer = s;
  longer.push_back(0);
  EXPECT_THROW(restore(longer), InputError);
  EXPECT_THROW(restore({}), InputError);
  std::vector<double> version = s;
  version[1] = 2;
  EXPECT_THROW(restore(version), InputError);
  /* another episode length: the clock does not fit */
  ExoEnvOptions shorter;
  shorter.episode_duration = 5;
  ExoEnv c = setup().make(shorter);
  EXPECT_THROW(c.restore_state(s), InputError);
  /* other gains: refused, naming the walker block */
  control::ReflexGains g = setup().gains;
  g.values[10] *= 1.01;
  ExoEnv e(*setup().model, setup().ctrl, g, setup().init);
  try {
    e.restore_state(s);
    ADD_FAILURE() << "other gains were accepted";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("walker"), std::string::npos) << err.what();
  }
  /* a fresh env's own state (no episode started) restores too, and then needs a reset */
  ExoEnv f = setup().make();
  const std::vector<double> fresh = *f.snapshot_state();
  EXPECT_NO_THROW(restore(fresh));
  EXPECT_LT(fresh.size(), s.size());
}

TEST(ExoEnvState, AVecEnvOfExoEnvsResumesExactly) {
  std::vector<std::unique_ptr<rl::Env>> envs;
  envs.push_back(std::make_unique<ExoEnv>(setup().make()));
  rl::VecEnv venv(std::move(envs), 9, 1);
  EXPECT_TRUE(venv.exact_resume_supported());
}

/* Training on real ExoEnvs: snapshot after iteration k → io::save_checkpoint → io::load_checkpoint → fresh
   environments and a fresh Trainer → restore → continue gives the uninterrupted run's log rows and parameters. */
std::vector<std::unique_ptr<rl::Env>> exo_envs(int n, const ExoEnvOptions& o) {
  std::vector<std::unique_ptr<rl::Env>> v;
  for (int i = 0; i < n; ++i) v.push_back(std::make_unique<ExoEnv>(setup().make(o)));
  return v;
}

std::vector<double> without_time(const rl::LogRow& r) {
  std::vector<double> v;
  for (std::size_t i = 0; i < r.names.size(); ++i)
    if (!rl::is_timing_column(r.names[i])) v.push_back(r.values[i]);
  return v;
}

TEST(ExoEnvState, TrainingThroughACheckpointFileEqualsTheUninterruptedRun) {
  ExoEnvOptions eo;
  eo.episode_duration = 0.3;  // 30 policy steps: episodes end and start within the rollouts
  rl::TrainerOptions o;
  o.seed = 5;
  o.policy.actor_hidden = {8};
  o.policy.critic_hidden = {8};
  o.ppo.n_steps = 24;  // not a divisor of the episode length: the snapshots hold episodes in progress
  o.ppo.minibatch_size = 16;
  o.ppo.n_epochs = 2;
  o.total_steps = 5 * 2 * 24;
  o.gail.enabled = true;
  o.gail.discriminator.hidden = {8};
  o.gail.discriminator.batch_size = 16;
  o.gail.discriminator.updates_per_iteration = 2;
  o.reward_weights = {{"disc", 1.0}, {"velocity", 1.0}};
  o.normalize_rewards = true;
  /* expert data: the reflex walk without torque */
  rl::ExpertData ex;
  {
    ExoEnv e = setup().make();
    std::vector<double> obs = e.reset(1);
    ex.observations.resize(18, 50);
    ex.next_observations.resize(18, 50);
    for (int k = 0; k < 50; ++k) {
      const std::vector<double> next = e.step(std::array<double, 4>{}).observation;
      for (int i = 0; i < 18; ++i) ex.observations(i, k) = obs[i], ex.next_observations(i, k) = next[i];
      obs = next;
    }
  }
  rl::VecEnv full_env(exo_envs(2, eo), 11, 2);
  ASSERT_TRUE(full_env.exact_resume_supported());
  rl::Trainer full(o, full_env, &ex);
  std::vector<std::vector<double>> full_rows;
  full.train([&](const rl::Progress&, const rl::LogRow& row) {
    full_rows.push_back(without_time(row));
    return true;
  });
  ASSERT_EQ(full_rows.size(), 5u);

  const exo::testing::ScratchDir scratch;
  const std::string ckpt = scratch.file("checkpoint.ckpt");
  std::vector<std::vector<double>> rows;
  {
    rl::VecEnv env(exo_envs(2, eo), 11, 1);
    rl::Trainer first(o, env, &ex);
    first.train([&](const rl::Progress& p, const rl::LogRow& row) {
      rows.push_back(without_time(row));
      return p.iteration < 2;
    });
    const rl::Snapshot s = first.snapshot();
    io::save_checkpoint(ckpt, {s.arrays, s.texts});
  }
  const io::CheckpointData d = io::load_checkpoint(ckpt);
  rl::VecEnv env(exo_envs(2, eo), 11, 2);
  rl::Trainer second(o, env, &ex);
  second.restore({d.arrays, d.texts});
  EXPECT_EQ(second.iteration(), 2);
  second.train([&](const rl::Progress&, const rl::LogRow& row) {
    rows.push_back(without_time(row));
    return true;
  });
  ASSERT_EQ(rows.size(), full_rows.size());
  /* bit for bit, NaN included (the episode means before the first episode ends) */
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), full_rows[i].size());
    EXPECT_EQ(std::memcmp(rows[i].data(), full_rows[i].data(), rows[i].size() * sizeof(double)), 0)
        << "log row " << i;
  }
  EXPECT_EQ(second.policy_params(), full.policy_params());
  EXPECT_EQ(second.discriminator_params(), full.discriminator_params());
  auto a = second.snapshot().arrays, b = full.snapshot().arrays;
  a["counters"].pop_back();  // wall-clock seconds
  b["counters"].pop_back();
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace exo::env
