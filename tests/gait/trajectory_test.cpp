#include "gait/trajectory.h"

#include <gtest/gtest.h>

#include "gait/closed_loop.h"
#include "io/hdf5.h"
#include "io/par.h"
#include "io/trajectory.h"
#include "io/yaml.h"
#include "testing/scratch_dir.h"

namespace exo::gait {
namespace {

/* A real 0.2 s reflex rollout, converted with to_episode, published with the one episode writer and
   read back with io::read_trajectories: every series survives with its units and columns (named
   blocks or extras). */
TEST(GaitTrajectory, ToEpisodeRoundTripsThroughTheEpisodeWriter) {
  const model::ModelSpec spec = model::make_model_spec(
      io::load_yaml_file(std::string(EXO_SOURCE_DIR) + "/data/models/h0914v3.yaml"));
  const sim::Model model(spec);
  const control::ControllerSpec ctrl = make_controller(model);
  std::vector<control::ParamValue> v;
  for (const io::ParEntry& e :
       io::load_par_file(std::string(EXO_SOURCE_DIR) + "/data/params/healthy_tuned.par"))
    v.push_back({e.name, e.best, e.mark});
  const control::ReflexGains gains = control::make_gains(ctrl.layout, v, "healthy_tuned.par");
  RolloutOptions ro;
  ro.duration = 0.2;
  ro.record_every = 2;
  const RolloutResult r =
      rollout(model, ctrl, gains, *model::find_initial_state(spec, "InitStateH0918Gait10ActA"), ro);
  ASSERT_EQ(r.status, sim::SimStatus::kOk);
  ASSERT_EQ(r.trajectory.rows(), 21u);

  const exo::Trajectory e = to_episode(r.trajectory, 0xfedcba9876543210ull, false, r.end_time);
  EXPECT_EQ(e.samples(), 21);
  EXPECT_EQ(e.q.units, "rad|m");
  EXPECT_EQ(e.exo_torque.units, "N*m");
  ASSERT_NE(e.find_extra("gait_state"), nullptr);
  ASSERT_NE(e.find_extra("com_position"), nullptr);
  EXPECT_EQ(e.find_extra("q"), nullptr);  // named blocks are not duplicated as extras
  EXPECT_FALSE(validate(e).has_value());

  testing::ScratchDir dir;
  const std::string path = (dir.path() / "episode.h5").string();
  {
    io::H5Writer w(path);
    w.create_group("/healthy");
    io::write_trajectory(w, "/healthy/episode_000", e);
    w.commit();
  }
  const std::vector<exo::Trajectory> back = io::load_trajectories(path, "/healthy");
  ASSERT_EQ(back.size(), 1u);
  const exo::Trajectory& b = back[0];
  EXPECT_EQ(b.seed, e.seed);
  EXPECT_FALSE(b.fell);
  EXPECT_DOUBLE_EQ(b.duration, r.end_time);
  ASSERT_EQ(b.samples(), e.samples());
  for (Eigen::Index i = 0; i < b.samples(); ++i) EXPECT_EQ(b.time[i], r.trajectory.time.at(i, 0));
  for (const Series* s : r.trajectory.all()) {
    if (s->name == "time") continue;
    const Block* blk = nullptr;
    for (const auto& [name, member] : kTrajectoryBlocks)
      if (s->name == name) blk = &(b.*member);
    if (!blk) blk = b.find_extra(s->name);
    ASSERT_NE(blk, nullptr) << s->name;
    EXPECT_EQ(blk->units, s->unit) << s->name;
    EXPECT_EQ(blk->columns, s->columns) << s->name;
    ASSERT_EQ(static_cast<std::size_t>(blk->values.rows()), s->rows()) << s->name;
    for (std::size_t row = 0; row < s->rows(); ++row)
      for (std::size_t col = 0; col < s->cols(); ++col)
        ASSERT_EQ(blk->values(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(col)),
                  s->at(row, col))
            << s->name;
  }
}

}  // namespace
}  // namespace exo::gait
