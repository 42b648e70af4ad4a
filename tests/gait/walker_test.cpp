#include "gait/walker.h"

#include <gtest/gtest.h>

#include <cmath>

#include "io/par.h"
#include "io/yaml.h"

namespace exo::gait {
namespace {

model::ModelSpec load_spec() {
  return model::make_model_spec(
      io::load_yaml_file(std::string(EXO_SOURCE_DIR) + "/data/models/h0914v3.yaml"));
}

control::ReflexGains load_gains(const control::ControllerSpec& c, const std::string& file) {
  std::vector<control::ParamValue> v;
  for (const io::ParEntry& e :
       io::load_par_file(std::string(EXO_SOURCE_DIR) + "/data/params/" + file))
    v.push_back({e.name, e.best, e.mark});
  return control::make_gains(c.layout, v, file);
}

void expect_same_blocks(const Trajectory& a, const Trajectory& b) {
  ASSERT_EQ(a.time, b.time);
  for (const auto& [name, member] : kTrajectoryBlocks) {
    ASSERT_EQ((a.*member).columns, (b.*member).columns) << name;
    ASSERT_EQ((a.*member).values, (b.*member).values) << name;
  }
}

/* The healthy model under its tuned gains, from the committed files (shared by the tests below). */
class WalkerTest : public ::testing::Test {
 protected:
  const model::ModelSpec spec = load_spec();
  const sim::Model model{spec};
  const control::ControllerSpec ctrl = make_controller(model);
  const control::ReflexGains gains = load_gains(ctrl, "healthy_tuned.par");
  const model::InitialState& init = *model::find_initial_state(spec, "InitStateH0918Gait10ActA");
};

TEST_F(WalkerTest, ZeroExoReproducesRolloutBitForBit) {
  RolloutOptions ro;
  ro.duration = 1.0;
  ro.start.extra_offsets = draw_offsets(7, 0.01);
  const RolloutResult ref = rollout(model, ctrl, gains, init, ro);
  ASSERT_EQ(ref.status, sim::SimStatus::kOk);

  Walker w(model);
  WalkerStart start;
  start.extra_offsets = ro.start.extra_offsets;
  ASSERT_EQ(w.reset(ctrl, gains, init, start), sim::SimStatus::kOk);
  EXPECT_EQ(w.initial_com_height(), ref.initial_com_height);
  Recorder rec([&] {
    std::vector<std::string> n;
    for (const model::Muscle& m : spec.muscles) n.push_back(m.name);
    return n;
  }());
  w.record(rec);
  const std::array<double, sim::kNumExo> zero{};
  const long n = std::lround(1.0 / ctrl.control_step);
  for (long k = 0; k < n; ++k) {
    ASSERT_EQ(w.step(zero), sim::SimStatus::kOk);
    w.record(rec);
  }
  expect_same_blocks(rec.trajectory(0, false, 1.0), ref.trajectory);
  EXPECT_EQ(w.integrator_steps(), ref.integrator_steps);
}

TEST_F(WalkerTest, ExoTorqueReachesTheSimAndChangesTheGait) {
  Walker a(model), b(model);
  ASSERT_EQ(a.reset(ctrl, gains, init), sim::SimStatus::kOk);
  ASSERT_EQ(b.reset(ctrl, gains, init), sim::SimStatus::kOk);
  const std::array<double, sim::kNumExo> zero{}, push = {20, 0, 0, 0}, huge = {500, -500, 0, 0};
  for (int k = 0; k < 20; ++k) {
    a.step(zero);
    b.step(push);
  }
  EXPECT_EQ(b.outputs().exo_torque[0], 20.0);
  /* a hip flexion torque on the right leg flexes the right hip more than without it */
  EXPECT_GT(b.outputs().observation[3], a.outputs().observation[3] + 1e-3);
  b.step(huge);
  EXPECT_EQ(b.outputs().exo_torque[0], model.options().exo_torque_limit);
  EXPECT_EQ(b.outputs().exo_torque[1], -model.options().exo_torque_limit);
}

TEST_F(WalkerTest, IntegratorStepBudgetEndsTheEpisodeAfterAValidStep) {
  Walker w(model);
  WalkerStart start;
  start.integrator_step_budget = 3;  // far below the steps one 5 ms control step takes
  ASSERT_EQ(w.reset(ctrl, gains, init, start), sim::SimStatus::kOk);
  EXPECT_FALSE(w.budget_exhausted());
  const std::array<double, sim::kNumExo> zero{};
  EXPECT_EQ(w.step(zero), sim::SimStatus::kIntegratorFailure);
  EXPECT_TRUE(w.budget_exhausted());
  EXPECT_GT(w.integrator_steps(), 3);
  EXPECT_NEAR(w.outputs().time, ctrl.control_step, 1e-12);  // the state reached is valid and kept
  EXPECT_EQ(w.step(zero), sim::SimStatus::kIntegratorFailure);  // no further advance
  EXPECT_NEAR(w.outputs().time, ctrl.control_step, 1e-12);
  /* a new episode starts with a fresh budget; 0 = no guard */
  ASSERT_EQ(w.reset(ctrl, gains, init), sim::SimStatus::kOk);
  EXPECT_FALSE(w.budget_exhausted());
  for (int k = 0; k < 10; ++k) ASSERT_EQ(w.step(zero), sim::SimStatus::kOk);
}

TEST(Walker, DrawOffsetsLeavesPelvisTranslationsAndIsSeeded) {
  const auto a = draw_offsets(3, 0.1), b = draw_offsets(3, 0.1), c = draw_offsets(4, 0.1);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_EQ(a[1], 0.0);
  EXPECT_EQ(a[2], 0.0);
  EXPECT_NE(a[0], 0.0);
  EXPECT_EQ(draw_offsets(3, 0.0), (std::array<double, sim::kNumCoords>{}));
}

}  // namespace
}  // namespace exo::gait
