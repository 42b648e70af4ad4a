// Integration: the GH2010v12 reflex controller (src/control) with SCONE's Hyfydy-optimised gains
// (data/params/gh2010_init.par) walks the Simbody model — the model, muscles, contact and sensors
// behave like SCONE's closely enough for a gait optimised elsewhere to carry over.
#include <gtest/gtest.h>

#include <cmath>

#include "control/gh2010.h"
#include "control/parameters.h"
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
  for (const auto& off : exo::control::initial_state_offsets(cspec.layout, gains))
    for (int i = 0; i < kNumCoords; ++i)
      if (off.coordinate == exo::sim::kCoordinateNames[i]) ro.offsets[i] = off.offset;
  const auto pose =
      exo::sim::make_pose(spec, *exo::model::find_initial_state(spec, "InitStateGait10"));
  std::vector<exo::control::MuscleSensors> ms;
  auto input = [&](const exo::sim::StepOutputs& o) {
    ms.resize(o.force.size());
    for (std::size_t i = 0; i < ms.size(); ++i)
      ms[i] = {o.force[i], o.norm_length[i], o.norm_velocity[i]};
    exo::control::ControllerInput in;
    in.time = o.time;
    in.muscles = ms;
    auto norm = [](const std::array<double, 3>& f) {
      return std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    };
    in.legs[0] = {norm(o.grf_r) / model.body_weight(), o.foot_com_r[0] - o.pelvis_com[0]};
    in.legs[1] = {norm(o.grf_l) / model.body_weight(), o.foot_com_l[0] - o.pelvis_com[0]};
    in.pelvis_tilt = {o.observation[0], o.observation[kNumCoords]};
    in.knee_angle[0] = {o.observation[4], o.observation[kNumCoords + 4]};
    in.knee_angle[1] = {o.observation[7], o.observation[kNumCoords + 7]};
    return in;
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
