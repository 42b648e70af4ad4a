#include "gait/closed_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "io/par.h"
#include "io/yaml.h"

namespace exo::gait {
namespace {

constexpr double kTol = 1e-12;

model::ModelSpec load_spec() {
  return model::make_model_spec(
      io::load_yaml_file(std::string(EXO_SOURCE_DIR) + "/data/models/h0914v3.yaml"));
}

control::ReflexGains init_gains(const control::ControllerSpec& c) {
  std::vector<control::ParamValue> v;
  for (const io::ParEntry& e :
       io::load_par_file(std::string(EXO_SOURCE_DIR) + "/data/params/gh2010_init.par"))
    v.push_back({e.name, e.best, e.mark});
  return control::make_gains(c.layout, v, "gh2010_init.par");
}

/* x component of R_z(a)·(x, y) */
double rx(double a, double x, double y) { return x * std::cos(a) - y * std::sin(a); }

TEST(ClosedLoop, LegInputsMatchHandKinematics) {
  const model::ModelSpec spec = load_spec();
  const double bw = 700.0;
  const SensorMap map = make_sensor_map(spec, bw);
  sim::StepOutputs out;
  const double tilt = 0.1, tx = 0.3, hip_r = 0.5, knee_l = -1.0;
  out.observation[0] = tilt;
  out.observation[1] = tx;
  out.observation[2] = 0.9;
  out.observation[3] = hip_r;
  out.observation[7] = knee_l;
  out.grf_r = {300, 400, 0};  // |F| = 500 N, friction included (magnitude, not vertical)
  out.grf_l = {0, 0, 0};
  const auto legs = compute_leg_inputs(spec, map, out);
  EXPECT_NEAR(legs[0].load, 500.0 / bw, kTol);
  EXPECT_EQ(legs[1].load, 0.0);
  /* pelvis COM (−0.0707, 0) and hip (−0.0707, −0.0661) in the pelvis frame: hip − COM = R(tilt)(0,
     −0.0661); calcn COM from the hip at zero angles: (−0.04877 + 0.1, −0.396 − 0.43 − 0.04195 +
     0.03) */
  const double hip_dx = rx(tilt, 0, -0.0661);
  const double right = hip_dx + rx(tilt + hip_r, 0.05123, -0.83795);
  const double left = hip_dx + rx(tilt, 0, -0.396) + rx(tilt + knee_l, 0.05123, -0.44195);
  EXPECT_NEAR(legs[0].sagittal_pos, right, 1e-12);
  EXPECT_NEAR(legs[1].sagittal_pos, left, 1e-12);
  /* at the zero pose the foot COM is 5.123 cm ahead of the pelvis COM whatever tx is */
  sim::StepOutputs zero;
  zero.observation[1] = 2.0;
  EXPECT_NEAR(compute_leg_inputs(spec, map, zero)[0].sagittal_pos, 0.05123, 1e-12);
  EXPECT_NEAR(compute_foot_x(spec, map, zero)[1], 2.0 - 0.0707 - 0.04877 + 0.1, 1e-12);
}

TEST(ClosedLoop, ControllerInputTakesDofsAndMusclesFromTheirSlots) {
  const model::ModelSpec spec = load_spec();
  const SensorMap map = make_sensor_map(spec, 700.0);
  sim::StepOutputs out;
  for (int i = 0; i < sim::kNumObs; ++i) out.observation[i] = 0.01 * (i + 1);
  out.time = 0.125;
  out.force = {0.5, 0.25};
  out.norm_length = {1.1, 0.9};
  out.norm_velocity = {-0.3, 0.2};
  std::vector<control::MuscleSensors> m;
  control::ControllerInput in;
  compute_controller_input(spec, map, out, m, in);
  EXPECT_EQ(in.time, 0.125);
  ASSERT_EQ(in.muscles.size(), 2u);
  EXPECT_EQ(in.muscles[1].F, 0.25);
  EXPECT_EQ(in.muscles[1].L, 0.9);
  EXPECT_EQ(in.muscles[0].V, -0.3);
  EXPECT_EQ(in.pelvis_tilt.value, 0.01);    // pelvis_tilt value
  EXPECT_EQ(in.pelvis_tilt.speed, 0.10);    // its speed (slot 9)
  EXPECT_EQ(in.knee_angle[0].value, 0.05);  // knee_angle_r (slot 4)
  EXPECT_EQ(in.knee_angle[0].speed, 0.14);
  EXPECT_EQ(in.knee_angle[1].value, 0.08);  // knee_angle_l (slot 7)
  EXPECT_EQ(in.knee_angle[1].speed, 0.17);
}

TEST(ClosedLoop, OffsetsComeFromTheGains) {
  const model::ModelSpec spec = load_spec();
  const sim::Model model(spec);
  const control::ControllerSpec c = make_controller(model);
  const control::ReflexGains g = init_gains(c);
  std::array<double, sim::kNumCoords> extra{};
  extra[4] = 0.5;
  const auto off = make_offsets(c, g, extra);
  EXPECT_EQ(off[0], g.values[c.layout.index("pelvis_tilt.offset")]);
  EXPECT_EQ(off[1], 0.0);  // tx, ty are not offset (SCONE initial_state_offset_exclude)
  EXPECT_EQ(off[2], 0.0);
  EXPECT_EQ(off[4], 0.5 + g.values[c.layout.index("knee_angle_r.offset")]);
  EXPECT_EQ(off[8], g.values[c.layout.index("ankle_angle_l.offset")]);
}

TEST(ClosedLoop, PlacementLoadSeenByTheController) {
  const model::ModelSpec spec = load_spec();
  const sim::Model model(spec);
  sim::SimData data(model);
  ASSERT_EQ(
      sim::reset(data, sim::make_pose(spec, *model::find_initial_state(spec, "InitStateGait10"))),
      sim::SimStatus::kOk);
  const SensorMap map = make_sensor_map(spec, model.body_weight());
  const auto legs = compute_leg_inputs(spec, map, data.outputs());
  /* placed at 0.2 BW vertical load (bisection to ~10 %); |GRF| ≥ the vertical part */
  const double vertical = (data.outputs().grf_r[1] + data.outputs().grf_l[1]) / model.body_weight();
  EXPECT_NEAR(vertical, 0.2, 0.03);
  EXPECT_GE(legs[0].load + legs[1].load, vertical - 1e-12);
}

TEST(ClosedLoop, SagittalPositionAgreesWithSimbodyComs) {
  /* cross-check: planar kinematics of the observed q vs the sim's own pelvis and calcn COMs
   * (Simbody) */
  const model::ModelSpec spec = load_spec();
  const sim::Model model(spec);
  sim::SimData data(model);
  ASSERT_EQ(sim::reset(data, sim::make_pose(spec, *model::find_initial_state(
                                                      spec, "InitStateH0918Gait10ActA"))),
            sim::SimStatus::kOk);
  const sim::StepOutputs& o = data.outputs();
  const auto legs = compute_leg_inputs(spec, make_sensor_map(spec, model.body_weight()), o);
  EXPECT_NEAR(legs[0].sagittal_pos, o.foot_com_r[0] - o.pelvis_com[0], 1e-9);
  EXPECT_NEAR(legs[1].sagittal_pos, o.foot_com_l[0] - o.pelvis_com[0], 1e-9);
  EXPECT_GT(std::abs(legs[0].sagittal_pos - legs[1].sagittal_pos),
            0.05);  // the legs are apart in this state
}

TEST(ClosedLoop, ShortRolloutIsBitIdenticalTwice) {
  const model::ModelSpec spec = load_spec();
  const sim::Model model(spec);
  const control::ControllerSpec c = make_controller(model);
  const control::ReflexGains g = init_gains(c);
  RolloutOptions o;
  o.duration = 0.3;
  const model::InitialState& init = *model::find_initial_state(spec, "InitStateH0918Gait10ActA");
  const RolloutResult a = rollout(model, c, g, init, o);
  const RolloutResult b = rollout(model, c, g, init, o);
  ASSERT_EQ(a.status, sim::SimStatus::kOk);
  EXPECT_NEAR(a.end_time, 0.3, 1e-12);
  ASSERT_EQ(a.trajectory.samples(), 61);  // t = 0 and 60 control steps
  EXPECT_EQ(std::memcmp(a.trajectory.time.data(), b.trajectory.time.data(), 61 * sizeof(double)), 0);
  for (const auto& [name, member] : kTrajectoryBlocks) {
    const Block &x = a.trajectory.*member, &y = b.trajectory.*member;
    ASSERT_EQ(x.values.size(), y.values.size()) << name;
    EXPECT_EQ(std::memcmp(x.values.data(), y.values.data(), x.values.size() * sizeof(double)), 0) << name;
    EXPECT_EQ(x.values.rows(), 61) << name;
  }
  /* recorded excitations are the controller's, within SCONE's clamp */
  EXPECT_GE(a.trajectory.excitation.values.minCoeff(), 0.01);
  EXPECT_LE(a.trajectory.excitation.values.maxCoeff(), 1.0);
  /* 100 Hz recording keeps every second sample */
  o.record_every = 2;
  const RolloutResult h = rollout(model, c, g, init, o);
  ASSERT_EQ(h.trajectory.samples(), 31);
  EXPECT_EQ(h.trajectory.q.values(5, 4), a.trajectory.q.values(10, 4));
}

TEST(ClosedLoop, InitialGuessWalksTwoSeconds) {
  const model::ModelSpec spec = load_spec();
  const sim::Model model(spec);
  const control::ControllerSpec c = make_controller(model);
  RolloutOptions o;
  o.duration = 2.0;
  const RolloutResult r = rollout(model, c, init_gains(c),
                                  *model::find_initial_state(spec, "InitStateH0918Gait10ActA"), o);
  EXPECT_EQ(r.status, sim::SimStatus::kOk);
  EXPECT_GT(r.average_speed(), 0.5);
  /* both legs pass through stance (state 0) and swing (state 3) */
  for (std::size_t leg = 0; leg < 2; ++leg) {
    bool stance = false, swing = false;
    for (double s : r.trajectory.gait_state.values.col(static_cast<Eigen::Index>(leg))) {
      stance |= s == 0.0;
      swing |= s == 3.0;
    }
    EXPECT_TRUE(stance && swing) << leg;
  }
}

TEST(ClosedLoop, IntegratorWorkGuardEndsTheEpisode) {
  /* the healthy walk takes ~9 integrator steps per 5 ms control step: a budget of 2 per step is
   * exhausted early */
  const model::ModelSpec spec = load_spec();
  const sim::Model model(spec);
  const control::ControllerSpec c = make_controller(model);
  RolloutOptions o;
  o.duration = 1.0;
  o.max_integrator_steps_per_control_step = 2;
  const RolloutResult r = rollout(model, c, init_gains(c),
                                  *model::find_initial_state(spec, "InitStateH0918Gait10ActA"), o);
  EXPECT_EQ(r.status, sim::SimStatus::kIntegratorFailure);
  EXPECT_GT(r.end_time, 0.0);
  EXPECT_LT(r.end_time, 1.0);
  EXPECT_GT(r.integrator_steps, 2 * 200);
  /* every control step reached is recorded, the last (valid) one included */
  EXPECT_EQ(r.trajectory.samples(), std::lround(r.end_time / c.control_step) + 1);
  o.max_integrator_steps_per_control_step = 50;
  EXPECT_EQ(rollout(model, c, init_gains(c),
                    *model::find_initial_state(spec, "InitStateH0918Gait10ActA"), o)
                .status,
            sim::SimStatus::kOk);
}

TEST(ClosedLoop, AFallEndsTheEpisodeWithItsStatus) {
  const model::ModelSpec spec = load_spec();
  const sim::Model model(spec);
  const control::ControllerSpec c = make_controller(model);
  control::ReflexGains g = init_gains(c);
  for (std::size_t i = 0; i < g.values.size(); ++i)
    if (c.layout.params[i].role == control::ParamRole::kController && i != c.stance_load_threshold)
      g.values[i] =
          std::clamp(0.0, c.layout.params[i].lower, c.layout.params[i].upper);  // limp: no reflexes
  RolloutOptions o;
  o.duration = 5.0;
  const RolloutResult r =
      rollout(model, c, g, *model::find_initial_state(spec, "InitStateH0918Gait10ActA"), o);
  EXPECT_EQ(r.status, sim::SimStatus::kFell);
  EXPECT_TRUE(r.failed());
  EXPECT_LT(r.end_time, 5.0);
  const Eigen::Index last = r.trajectory.samples() - 1;
  EXPECT_TRUE(r.trajectory.fell);
  EXPECT_NEAR(r.trajectory.time[last], r.end_time, 1e-12);
  EXPECT_LT(r.trajectory.com_position.values(last, 1), 0.85 * r.initial_com_height);
}

}  // namespace
}  // namespace exo::gait
