// Integration: the GH2010v12 reflex controller (src/control) with SCONE's Hyfydy-optimised gains
// (data/params/gh2010_init.par) walks the Simbody model — the model, muscles, contact and sensors
// behave like SCONE's closely enough for a gait optimised elsewhere to carry over.
#include <gtest/gtest.h>

#include <cmath>

#include "control/gh2010.h"
#include "control/parameters.h"
#include "gait/closed_loop.h"
#include "io/par.h"
#include "io/yaml.h"
#include "model/model_spec.h"
#include "sim/sim.h"

namespace {

using exo::sim::kNumCoords;

TEST(SimWalk, ReflexControllerWalksFiveSecondsWithAlternatingStance) {
  const auto spec = exo::model::make_model_spec(
      exo::io::load_yaml_file(EXO_SOURCE_DIR "/data/models/h0914v3.yaml"));
  std::vector<std::string> names;
  for (const auto& m : spec.muscles) names.push_back(m.name);
  const auto cspec = exo::control::make_gh2010v12_spec(names);
  std::vector<exo::control::ParamValue> values;
  const std::string par = EXO_SOURCE_DIR "/data/params/gh2010_init.par";
  for (const auto& e : exo::io::load_par_file(par)) values.push_back({e.name, e.best, e.mark});
  const auto gains = exo::control::make_gains(cspec.layout, values, par);

  exo::sim::Model model(spec);
  exo::sim::SimData d(model);
  exo::sim::ResetOptions ro;
  ro.offsets = exo::gait::make_offsets(cspec, gains);
  const auto pose =
      exo::sim::make_pose(spec, *exo::model::find_initial_state(spec, "InitStateGait10"));
  const exo::gait::SensorMap map = exo::gait::make_sensor_map(spec, model.body_weight());
  std::vector<exo::control::MuscleSensors> ms;
  exo::control::ControllerInput cin;
  auto input = [&](const exo::sim::StepOutputs& o) -> const exo::control::ControllerInput& {
    exo::gait::compute_controller_input(spec, map, o, ms, cin);
    return cin;
  };
  /* SCONE's start: fibres at 0.05, controller at t = 0, fibres re-equilibrated at its excitations.
   */
  ASSERT_EQ(exo::sim::reset(d, pose, ro), exo::sim::SimStatus::kOk);
  auto rs = exo::control::make_reflex_state(cspec);
  std::vector<double> u(names.size());
  exo::control::compute_excitations(cspec, gains, input(d.outputs()), rs, u);
  ro.activations = u;
  ASSERT_EQ(exo::sim::reset(d, pose, ro), exo::sim::SimStatus::kOk);
  const std::array<double, exo::sim::kNumExo> exo{};
  double max_load[2] = {0, 0}, min_load[2] = {1e9, 1e9};
  for (int k = 0; k < 1000; ++k) {
    ASSERT_EQ(exo::sim::step(d, u, exo), exo::sim::SimStatus::kOk) << "at t = " << d.time();
    const auto& o = d.outputs();
    /* Cross-check: Simbody's foot COM against src/gait's Simbody-free kinematics of the same q. */
    const auto foot_x = exo::gait::compute_foot_x(spec, map, o);
    ASSERT_NEAR(o.foot_com_r[0], foot_x[0], 1e-9);
    ASSERT_NEAR(o.foot_com_l[0], foot_x[1], 1e-9);
    if (o.time > 1.0) {
      const double load[2] = {o.grf_r[1] / model.body_weight(), o.grf_l[1] / model.body_weight()};
      for (int leg = 0; leg < 2; ++leg) {
        max_load[leg] = std::max(max_load[leg], load[leg]);
        min_load[leg] = std::min(min_load[leg], load[leg]);
      }
    }
    exo::control::compute_excitations(cspec, gains, input(o), rs, u);
  }
  const double distance = d.outputs().observation[1];
  EXPECT_GT(distance, 3.5);  // ≈ 0.9 m/s (SCONE's Hyfydy optimum walks at ≈ 1 m/s)
  EXPECT_LT(distance, 7.0);
  for (int leg = 0; leg < 2; ++leg) {
    EXPECT_GT(max_load[leg], 0.9) << leg;  // each leg carries the body in its stance
    EXPECT_EQ(min_load[leg], 0.0) << leg;  // and leaves the ground in its swing
  }
  EXPECT_GT(d.outputs().com_position[1], 0.8);
}

}  // namespace
