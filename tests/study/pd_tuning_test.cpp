// The pd_tracking baseline end to end: its rollouts (torque only after a leg's first heel strike, within the
// limit), its tuning (never worse on validation than no torque; its seeds are the validation seeds) and the
// guarantee that it never sees a reported seed (the evaluate stage refuses one).
#include "study/pd_tuning.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "core/error.h"
#include "core/rng.h"
#include "gait/walker.h"
#include "io/yaml.h"
#include "metrics/gait.h"
#include "study/evaluation.h"

namespace exo::study {
namespace {

const std::string kSource = EXO_SOURCE_DIR;

struct Fixture {
  Node root = io::load_yaml_file(kSource + "/pipeline.yaml");
  std::unique_ptr<Subject> healthy =
      load_subject(root, kSource, "healthy", kSource + "/data/params/healthy_tuned.par");
  std::unique_ptr<Subject> patient =
      load_subject(root, kSource, "patient", kSource + "/data/params/patient_tuned.par");
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

PdTuningInputs inputs(double duration) {
  PdTuningInputs in;
  in.healthy = fixture().healthy.get();
  in.patient = fixture().patient.get();
  in.env.episode_duration = duration;
  in.metrics.skip_initial = 0.5;
  env::ExoEnvOptions long_walk;
  long_walk.episode_duration = 6;
  in.expert = {run_rollout(*in.healthy, long_walk, 11, nullptr).trajectory};
  in.seed = 1234;
  in.work_dir = ::testing::TempDir();
  return in;
}

TEST(PdTuning, ItsRolloutsPushOnlyAfterALegsFirstHeelStrikeAndWithinTheLimit) {
  const PdTuningInputs in = inputs(3);
  metrics::GaitOptions g;
  g.body_mass = model::total_mass(in.healthy->spec);
  PdTracking pd;
  pd.reference = healthy_reference_cycle(in.expert, g);
  pd.gains = {300, 20, 300, 20};
  const Rollout r = run_rollout(*in.patient, in.env, 5, Drive(&pd), "pd");
  const Eigen::MatrixXd& tau = r.trajectory.exo_torque.values;
  ASSERT_GT(tau.rows(), 100);
  EXPECT_EQ(tau.row(0).cwiseAbs().maxCoeff(), 0.0);  // no leg has struck at t = 0
  EXPECT_GT(tau.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_LE(tau.cwiseAbs().maxCoeff(), in.env.action_scale + 1e-9);
  /* the same drive on the same seed: the same rollout (the tracker's state is the rollout's own) */
  const Rollout again = run_rollout(*in.patient, in.env, 5, Drive(&pd), "pd");
  EXPECT_EQ(r.trajectory.q.values, again.trajectory.q.values);
}

/* the torques' sign: stiff knee tracking brings the patient's mean knee cycle closer to the tracked one than no
   torque does (a sign error pushes it away). (Hip tracking makes this patient fall within seconds even at
   kp = 10 N·m/rad: the tuning, in log space, can turn it off.) */
TEST(PdTuning, KneeTrackingBringsTheKneeCloserToTheReferenceCycle) {
  const PdTuningInputs in = inputs(6);
  metrics::GaitOptions g;
  g.body_mass = model::total_mass(in.healthy->spec);
  g.skip_initial = 1;
  PdTracking pd;
  pd.reference = healthy_reference_cycle(in.expert, g);
  const std::vector<metrics::Feature> f = {{"q", "knee_angle_r"}};
  auto error = [&](const control::PdGains& gains) {
    pd.gains = gains;
    const Rollout r = run_rollout(*in.patient, in.env, 5, Drive(&pd), "pd");
    EXPECT_FALSE(r.fell);
    const metrics::CycleProfile p = metrics::compute_cycle_profile({r.trajectory}, f, "r", g);
    EXPECT_EQ(p.rollouts, 1);
    double sum = 0;
    for (Eigen::Index i = 0; i + 1 < p.mean.rows(); ++i)
      sum += std::pow(p.mean(i, 0) - pd.reference.right.at(static_cast<double>(i) / (p.mean.rows() - 1))[1], 2);
    return sum / static_cast<double>(p.mean.rows() - 1);
  };
  const double none = error({}), stiff = error({0, 0, 100, 5});
  EXPECT_LT(stiff, 0.8 * none) << "no torque " << none << ", knee tracking " << stiff;
}

TEST(PdTuning, IsNeverWorseOnValidationThanNoTorqueAndRecordsItsSeeds) {
  const PdTuningInputs in = inputs(2.5);
  PdTuningOptions o;
  o.episodes = 2;
  o.max_evaluations = 8;
  o.population = 4;
  const PdTuningResult r = tune_pd_tracking(in, o, nullptr);
  EXPECT_LE(r.cost, r.zero_cost);
  EXPECT_LE(r.cost, r.start_cost);
  EXPECT_EQ(r.pd.tuning_seeds, pd_validation_seeds(in.seed, 2));
  for (double g : {r.pd.gains.kp_hip, r.pd.gains.kp_knee}) EXPECT_TRUE(g >= 0 && g <= o.kp_max);
  for (double g : {r.pd.gains.kd_hip, r.pd.gains.kd_knee}) EXPECT_TRUE(g >= 0 && g <= o.kd_max);
}

/* the pipeline's stage seeds: tune_pd's validation seeds and evaluate's reported seeds never meet */
TEST(PdTuning, NeverSeesTheReportedSeeds) {
  const std::uint64_t seed = static_cast<std::uint64_t>(fixture().root.get_int("seed", 0));
  const std::vector<std::uint64_t> tuning = pd_validation_seeds(derive_seed(seed, "tune_pd"), 1000);
  const std::set<std::uint64_t> seen(tuning.begin(), tuning.end());
  const std::uint64_t evaluate = derive_seed(seed, "evaluate");
  for (int k = 0; k < 1000; ++k) EXPECT_EQ(seen.count(gait::episode_seed(evaluate, k)), 0u) << k;

  PdTracking pd;
  pd.tuning_seeds = tuning;
  EXPECT_NO_THROW(check_unseen_by_tuning(pd, 10, evaluate, "pd_tracking.h5"));
  /* tuned on the reported seeds themselves: refused, naming the file */
  pd.tuning_seeds = pd_validation_seeds(derive_seed(seed, "tune_pd"), 4);
  pd.tuning_seeds.push_back(gait::episode_seed(evaluate, 7));
  try {
    check_unseen_by_tuning(pd, 10, evaluate, "pd_tracking.h5");
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pd_tracking.h5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rollout 7"), std::string::npos) << e.what();
  }
}

TEST(PdTuning, ItsFileReadsBackAsWritten) {
  const PdTuningInputs in = inputs(2);
  metrics::GaitOptions g;
  g.body_mass = model::total_mass(in.healthy->spec);
  PdTracking pd;
  pd.reference = healthy_reference_cycle(in.expert, g);
  pd.gains = {1.5, 2.5, 3.5, 4.5};
  pd.tuning_seeds = {1, 18446744073709551615ull};
  const std::string path = ::testing::TempDir() + "/pd_tracking_roundtrip.h5";
  save_pd_tracking(path, pd, io::Provenance{});
  const PdTracking back = load_pd_tracking(path);
  EXPECT_EQ(back.tuning_seeds, pd.tuning_seeds);
  EXPECT_EQ(back.gains.kd_knee, 4.5);
  EXPECT_EQ(back.reference.stride_time, pd.reference.stride_time);
  EXPECT_EQ(back.reference.left.qdot, pd.reference.left.qdot);
}

}  // namespace
}  // namespace exo::study
