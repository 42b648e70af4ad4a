// The evaluation's rollout: without a policy it is the reflex gait itself (no exo torque) recorded at the policy
// rate from t = 0; the same seed gives the same rollout.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "io/yaml.h"
#include "rl/policy.h"
#include "rl/trainer.h"
#include "study/evaluation.h"

namespace exo::study {
namespace {

const std::string kSource = EXO_SOURCE_DIR;

TEST(Evaluation, RolloutWithoutPolicyIsTheReflexGaitAtThePolicyRate) {
  const Node root = io::load_yaml_file(kSource + "/pipeline.yaml");
  const auto s = load_subject(root, kSource, "healthy", kSource + "/data/params/healthy_tuned.par");
  env::ExoEnvOptions o;
  o.episode_duration = 1.0;
  const Rollout a = run_rollout(*s, o, 7, nullptr);
  EXPECT_FALSE(a.fell);
  EXPECT_EQ(a.status, sim::SimStatus::kOk);
  EXPECT_NEAR(a.duration, 1.0, 1e-9);
  ASSERT_EQ(a.trajectory.samples(), std::lround(1.0 / o.policy_period) + 1);
  EXPECT_NEAR(a.trajectory.time[1] - a.trajectory.time[0], o.policy_period, 1e-12);
  EXPECT_EQ(a.trajectory.seed, 7);
  EXPECT_FALSE(a.trajectory.fell);
  EXPECT_GT(a.speed, 0.5);
  EXPECT_EQ(a.trajectory.exo_torque.values.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(a.trajectory.gait_state.values.cols(), 2);
  const Rollout b = run_rollout(*s, o, 7, nullptr);
  EXPECT_EQ(a.trajectory.q.values, b.trajectory.q.values);
  const Rollout c = run_rollout(*s, o, 8, nullptr);
  EXPECT_NE(a.trajectory.q.values, c.trajectory.q.values);  // seed 8 draws other start offsets
}

/* A policy whose numbers pass the checkpoint checks (finite floats) but overflow in the network: its non-finite
   action is an InputError naming the checkpoint, the rollout, the action component and the step, not an abort. */
TEST(Evaluation, ANonFiniteActionIsAnErrorNamingItsCause) {
  const Node root = io::load_yaml_file(kSource + "/pipeline.yaml");
  const auto s = load_subject(root, kSource, "patient", kSource + "/data/params/patient_tuned.par");
  rl::PolicyOptions p;
  p.observation_size = 18;
  p.action_size = 4;
  p.actor_hidden = {8};
  p.critic_hidden = {8};
  rl::Snapshot snap;
  snap.texts["policy/options"] = "obs=18 act=4 activation=tanh actor=8 critic=8 std0=0.5 normalize=1";
  const int n = rl::ActorCritic<float>(p).num_params();
  snap.arrays["policy/params"].assign(static_cast<std::size_t>(n), 3e38);  // finite floats; their sums overflow
  snap.arrays["obs_norm/mean"].assign(18, -1e6);  // every normalised input at the +10 clip: all sums grow
  snap.arrays["obs_norm/var"].assign(18, 1.0);
  snap.arrays["obs_norm/count"] = {1.0};
  const rl::SnapshotPolicy policy(snap, "policy.ckpt");
  env::ExoEnvOptions o;
  o.episode_duration = 0.5;
  try {
    (void)run_rollout(*s, o, 7, &policy, "corrected rollout 3");
    ADD_FAILURE() << "a non-finite action was stepped with";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("policy.ckpt: corrected rollout 3: the policy's action[0] (hip_flexion_r) is ", 0), 0u) << m;
    EXPECT_NE(m.find("at policy step 1 (t = 0.000 s) from a finite observation"), std::string::npos) << m;
  }
  /* the environment itself refuses a non-finite action with an error naming the component, never an abort */
  env::ExoEnv e(*s->model, s->controller, s->gains, s->init, o);
  e.reset(1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  try {
    e.step(std::array<double, 4>{0.1, nan, 0.0, 0.0});
    ADD_FAILURE() << "a NaN action was stepped with";
  } catch (const std::runtime_error& err) {
    EXPECT_EQ(std::string(err.what()), "action[1] (knee_angle_r) is NaN at policy step 1 (t = 0.000 s)");
  }
}

}  // namespace
}  // namespace exo::study

namespace exo::study {
namespace {

/* A push at its scheduled time with its scheduled impulse (10 % body weight for 0.2 s, from 1.5 s): the pushed
   and the unpushed rollout of one seed agree until the push and part after it; the push's impulse is force ×
   0.2 s, the COM velocity gains about that impulse over the body mass */
TEST(Evaluation, APushActsAtItsScheduledTimeWithItsScheduledImpulse) {
  const Node root = io::load_yaml_file(kSource + "/pipeline.yaml");
  const auto s = load_subject(root, kSource, "healthy", kSource + "/data/params/healthy_tuned.par");
  env::ExoEnvOptions o;
  o.episode_duration = 2.5;
  const double weight = s->model->body_weight(), mass = model::total_mass(s->spec);
  RolloutPerturbation p;
  p.push = env::Push{1.5, 0.2, 0.1 * weight};
  const Rollout pushed = run_rollout(*s, o, 7, nullptr, "pushed", p);
  const Rollout plain = run_rollout(*s, o, 7, nullptr, "plain");
  EXPECT_NEAR(pushed.push_applied_from, 1.5, 1e-9);
  EXPECT_NEAR(pushed.push_impulse, 0.1 * weight * 0.2, 1e-9 * weight);
  EXPECT_EQ(plain.push_impulse, 0.0);
  EXPECT_TRUE(std::isnan(plain.push_applied_from));
  const Trajectory& a = pushed.trajectory;
  const Trajectory& b = plain.trajectory;
  const auto at = [&](double t) { return static_cast<Eigen::Index>(std::lround(t / o.policy_period)); };
  ASSERT_GT(a.samples(), at(1.8));
  EXPECT_EQ(a.q.values.topRows(at(1.5) + 1), b.q.values.topRows(at(1.5) + 1));  // nothing before the push
  EXPECT_NE(a.q.values.row(at(1.6)), b.q.values.row(at(1.6)));
  /* the COM's forward velocity gained over the push: the impulse / mass, less what the feet's changed ground
     forces took back over 0.2 s */
  const int vx = 0;
  const double gain = (a.com_velocity.values(at(1.7), vx) - a.com_velocity.values(at(1.5), vx)) -
                      (b.com_velocity.values(at(1.7), vx) - b.com_velocity.values(at(1.5), vx));
  const double expected = 0.1 * weight * 0.2 / mass;
  EXPECT_GT(gain, 0.5 * expected);
  EXPECT_LT(gain, 1.5 * expected);
}

}  // namespace
}  // namespace exo::study
