#include "tune/tune.h"

#include <gtest/gtest.h>

#include <cstring>

#include "core/error.h"
#include "gait/walker.h"
#include "io/par.h"
#include "io/yaml.h"

namespace exo::tune {
namespace {

struct Rig {
  Rig()
      : spec(model::make_model_spec(
            io::load_yaml_file(std::string(EXO_SOURCE_DIR) + "/data/models/h0914v3.yaml"))),
        model(spec),
        controller(gait::make_controller(model)),
        init(*model::find_initial_state(spec, "InitStateH0918Gait10ActA")) {
    std::vector<control::ParamValue> v;
    for (const io::ParEntry& e :
         io::load_par_file(std::string(EXO_SOURCE_DIR) + "/data/params/gh2010_init.par"))
      v.push_back({e.name, e.best, e.mark});
    gains = control::make_gains(controller.layout, v, "gh2010_init.par");
    options.rollout.duration = 0.4;
    options.objective.target_speed = 1.2;
    options.objective.speed_start_time = 0.2;
    options.free = {"S00111.soleus.KF", "S00011.vasti.KF", "pelvis_tilt.offset"};
    options.seed = 11;
  }
  model::ModelSpec spec;
  sim::Model model;
  control::ControllerSpec controller;
  model::InitialState init;
  control::ReflexGains gains;
  TuneOptions options;
};

void expect_same(const TuneResult& a, const TuneResult& b) {
  ASSERT_EQ(a.gains.values.size(), b.gains.values.size());
  EXPECT_EQ(std::memcmp(a.gains.values.data(), b.gains.values.data(),
                        a.gains.values.size() * sizeof(double)),
            0);
  EXPECT_EQ(a.final.terms.total, b.final.terms.total);
  EXPECT_EQ(a.evaluations, b.evaluations);
}

TEST(Tune, ParallelEvaluationKeepsOrderAndValues) {
  Rig rig;
  std::vector<control::ReflexGains> points(3, rig.gains);
  points[1].values[rig.controller.layout.index("S00111.soleus.KF")] *= 1.1;
  points[2].values[rig.controller.layout.index("S00011.vasti.KF")] *= 0.9;
  rig.options.threads = 3;
  const std::vector<Evaluation> par =
      evaluate_many(rig.model, rig.controller, points, rig.init, rig.options);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Evaluation one =
        evaluate_gains(rig.model, rig.controller, points[i], rig.init, rig.options);
    EXPECT_EQ(par[i].terms.total, one.terms.total) << i;
    EXPECT_EQ(par[i].average_speed, one.average_speed) << i;
  }
  EXPECT_NE(par[0].terms.total, par[1].terms.total);
}

/* Perturbed-start episodes: the objective is the mean over the start and its perturbed copies, the
   perturbations are the same for every call (common random numbers), and with zero spread the
   mean of identical rollouts is the single rollout. */
TEST(Tune, EpisodesAverageTheObjectiveOverPerturbedStarts) {
  Rig rig;
  const Evaluation one =
      evaluate_gains(rig.model, rig.controller, rig.gains, rig.init, rig.options);
  rig.options.episodes = 3;
  const Evaluation same =
      evaluate_gains(rig.model, rig.controller, rig.gains, rig.init, rig.options);
  EXPECT_NEAR(same.terms.total, one.terms.total, 1e-12 * std::abs(one.terms.total));
  EXPECT_NEAR(same.average_speed, one.average_speed, 1e-12);
  rig.options.offset_std = 0.02;
  rig.options.offset_seed = 5;
  const Evaluation a = evaluate_gains(rig.model, rig.controller, rig.gains, rig.init, rig.options);
  const Evaluation b = evaluate_gains(rig.model, rig.controller, rig.gains, rig.init, rig.options);
  EXPECT_EQ(a.terms.total, b.terms.total);
  EXPECT_NE(a.terms.total, one.terms.total);
  /* The mean, episode by episode: the first episode is the unperturbed one. */
  double sum = one.terms.total;
  for (int k = 1; k < 3; ++k) {
    TuneOptions ok = rig.options;
    ok.episodes = 1;
    ok.rollout.start.extra_offsets = gait::draw_offsets(5 + k, 0.02);
    sum += evaluate_gains(rig.model, rig.controller, rig.gains, rig.init, ok).terms.total;
  }
  EXPECT_NEAR(a.terms.total, sum / 3, 1e-9 * std::abs(sum));
  /* The residuals still square-sum to the total (what Ceres minimises). */
  double sq = 0;
  for (double r : a.terms.residuals()) sq += r * r;
  EXPECT_NEAR(sq, a.terms.total, 1e-9 * a.terms.total);
  rig.options.episodes = 0;
  EXPECT_TRUE(rig.options.validate().has_value());
}

TEST(Tune, FixedSeedAndThreadsGiveIdenticalResultsAndNeverWorsen) {
  Rig rig;
  rig.options.cmaes_evaluations = 8;
  rig.options.cmaes_population = 4;
  rig.options.ceres_iterations = 1;
  rig.options.threads = 2;
  const TuneResult a = tune_gains(rig.model, rig.controller, rig.gains, rig.init, rig.options);
  const TuneResult b = tune_gains(rig.model, rig.controller, rig.gains, rig.init, rig.options);
  expect_same(a, b);
  rig.options.threads = 1;
  expect_same(a, tune_gains(rig.model, rig.controller, rig.gains, rig.init, rig.options));
  EXPECT_LE(a.after_cmaes.terms.total, a.initial.terms.total);
  EXPECT_LE(a.final.terms.total, a.after_cmaes.terms.total);
  EXPECT_TRUE(a.ceres_ran);
  EXPECT_TRUE(a.ceres_usable);
  EXPECT_NE(a.ceres_report.find("Solver Summary"), std::string::npos);
  EXPECT_GE(a.cmaes_evaluations, 8);
  /* only the free parameters moved */
  for (std::size_t i = 0; i < a.gains.values.size(); ++i) {
    const std::string& n = rig.controller.layout.params[i].name;
    if (n != "S00111.soleus.KF" && n != "S00011.vasti.KF" && n != "pelvis_tilt.offset") {
      EXPECT_EQ(a.gains.values[i], rig.gains.values[i]) << n;
    }
  }
  EXPECT_TRUE(control::gains_within_bounds(rig.controller.layout, a.gains));
}

TEST(Tune, CeresAloneReducesASpeedError) {
  Rig rig;
  rig.options.ceres_iterations = 2;
  rig.options.threads = 2;
  const TuneResult r = tune_gains(rig.model, rig.controller, rig.gains, rig.init, rig.options);
  EXPECT_TRUE(r.ceres_ran);
  EXPECT_LT(r.final.terms.total, r.initial.terms.total);
  EXPECT_EQ(r.cmaes_evaluations, 0);
  /* 1 start + per Jacobian 2n + 1 rollouts (n = 3) + trial points + 1 final check */
  EXPECT_GE(r.evaluations, 1 + 7 + 1);
}

TEST(Tune, RejectsUnknownFreeParameterAndBadOptions) {
  Rig rig;
  rig.options.free = {"S00011.vasti.KX"};
  EXPECT_THROW(tune_gains(rig.model, rig.controller, rig.gains, rig.init, rig.options), InputError);
  rig.options.free = {};
  rig.options.relative_step = 0;
  EXPECT_THROW(tune_gains(rig.model, rig.controller, rig.gains, rig.init, rig.options), InputError);
}

}  // namespace
}  // namespace exo::tune
