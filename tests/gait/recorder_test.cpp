#include "gait/recorder.h"

#include <gtest/gtest.h>

#include "gait/closed_loop.h"
#include "io/hdf5.h"
#include "io/par.h"
#include "io/trajectory.h"
#include "io/yaml.h"
#include "testing/scratch_dir.h"

namespace exo::gait {
namespace {

/* A real 0.2 s reflex rollout recorded into the one episode type, published with the one episode writer and read
   back with io::read_trajectories: every block survives with its units and columns, bit for bit. */
TEST(Recorder, RolloutRoundTripsThroughTheEpisodeWriter) {
  const model::ModelSpec spec = model::make_model_spec(
      io::load_yaml_file(std::string(EXO_SOURCE_DIR) + "/data/models/h0914v3.yaml"));
  const sim::Model model(spec);
  const control::ControllerSpec ctrl = make_controller(model);
  std::vector<control::ParamValue> v;
  for (const io::ParEntry& e : io::load_par_file(std::string(EXO_SOURCE_DIR) + "/data/params/healthy_tuned.par"))
    v.push_back({e.name, e.best, e.mark});
  const control::ReflexGains gains = control::make_gains(ctrl.layout, v, "healthy_tuned.par");
  RolloutOptions ro;
  ro.duration = 0.2;
  ro.record_every = 2;
  RolloutResult r = rollout(model, ctrl, gains, *model::find_initial_state(spec, "InitStateH0918Gait10ActA"), ro);
  ASSERT_EQ(r.status, sim::SimStatus::kOk);
  Trajectory& e = r.trajectory;
  ASSERT_EQ(e.samples(), 21);
  EXPECT_FALSE(e.fell);
  EXPECT_EQ(e.duration, r.end_time);
  EXPECT_EQ(e.q.units, "rad|m");
  EXPECT_EQ(e.exo_torque.units, "N*m");
  EXPECT_EQ(e.metabolic_power.columns, std::vector<std::string>{"total"});
  for (const auto& [name, member] : kTrajectoryBlocks) EXPECT_FALSE((e.*member).empty()) << name;
  EXPECT_TRUE(e.extra.empty());
  EXPECT_FALSE(validate(e).has_value());
  e.seed = static_cast<std::int64_t>(0xfedcba9876543210ull);

  testing::ScratchDir dir;
  const std::string path = (dir.path() / "episode.h5").string();
  {
    io::H5Writer w(path);
    w.create_group("/healthy");
    io::write_trajectory(w, "/healthy/episode_000", e);
    w.commit();
  }
  const std::vector<Trajectory> back = io::load_trajectories(path, "/healthy");
  ASSERT_EQ(back.size(), 1u);
  const Trajectory& b = back[0];
  EXPECT_EQ(b.seed, e.seed);
  EXPECT_FALSE(b.fell);
  EXPECT_DOUBLE_EQ(b.duration, r.end_time);
  EXPECT_EQ(b.time, e.time);
  for (const auto& [name, member] : kTrajectoryBlocks) {
    EXPECT_EQ((b.*member).units, (e.*member).units) << name;
    EXPECT_EQ((b.*member).columns, (e.*member).columns) << name;
    EXPECT_EQ((b.*member).values, (e.*member).values) << name;
  }
}

/* Rows beyond the initial capacity, with and without the reflex state and the detail extras. */
TEST(Recorder, GrowsAndRecordsOptionalBlocks) {
  const std::vector<std::string> muscles = {"a_r", "b_l"};
  sim::StepOutputs o;
  o.excitation = o.activation = o.force = o.norm_length = o.norm_velocity = o.fiber_length = o.metabolic_power = {0.1, 0.2};
  Recorder plain(muscles, true);
  const std::array<double, 2> feet = {0.3, -0.1};
  const std::vector<double> u = {0.5, 0.6};
  for (int k = 0; k < 200; ++k) {
    o.time = 0.01 * k;
    o.metabolic_total = k;
    plain.append(o, feet, u, nullptr);
  }
  ASSERT_EQ(plain.samples(), 200);
  const Trajectory t = plain.trajectory(3, true, 1.99);
  EXPECT_EQ(t.samples(), 200);
  EXPECT_EQ(t.seed, 3);
  EXPECT_TRUE(t.fell);
  EXPECT_EQ(t.metabolic_power.values(199, 0), 199.0);
  EXPECT_EQ(t.excitation.values(150, 1), 0.6);
  EXPECT_EQ(t.foot_position.values(10, 0), 0.3);
  EXPECT_TRUE(t.gait_state.empty());  // no reflex controller: not recorded
  ASSERT_NE(t.find_extra("muscle_metabolic_power"), nullptr);
  ASSERT_NE(t.find_extra("cop_r"), nullptr);
  EXPECT_EQ(t.find_extra("fiber_length")->values(42, 1), 0.2);
  EXPECT_FALSE(validate(t).has_value());
  EXPECT_TRUE(Recorder(muscles).trajectory(0, false, 0).extra.empty());
}

}  // namespace
}  // namespace exo::gait
