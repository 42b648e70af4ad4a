// Episode files: the .sto table of a recorded episode (columns, rows, values) and the GAIL expert data made from
// episodes (pelvis_tx zeroed, next-row pairing, the policy-period check).
#include <gtest/gtest.h>

#include "core/error.h"
#include "gait/closed_loop.h"
#include "io/yaml.h"
#include "sim/sim.h"
#include "study/episodes.h"
#include "study/subject.h"

namespace exo::study {
namespace {

const std::string kSource = EXO_SOURCE_DIR;

/* a short recorded reflex walk of the healthy subject at 100 Hz */
gait::RolloutResult short_walk(const Subject& s, double seconds) {
  gait::RolloutOptions ro;
  ro.duration = seconds;
  ro.record_every = 2;
  return gait::rollout(*s.model, s.controller, s.gains, s.init, ro);
}

TEST(Episodes, StoHasEveryCoordinateValueSpeedAndActivation) {
  const Node root = io::load_yaml_file(kSource + "/pipeline.yaml");
  const auto s = load_subject(root, kSource, "healthy", kSource + "/data/params/healthy_tuned.par");
  const gait::RolloutResult r = short_walk(*s, 0.2);
  const io::StoTable t = make_sto(s->spec, r.trajectory, "walk");
  ASSERT_EQ(t.columns.size(), 9u + 9u + 14u);
  EXPECT_EQ(t.columns[0], "/jointset/ground_pelvis/pelvis_tilt/value");
  EXPECT_EQ(t.columns[9 + 4], "/jointset/knee_r/knee_angle_r/speed");
  EXPECT_EQ(t.columns[18], "/forceset/" + s->spec.muscles[0].name + "/activation");
  ASSERT_EQ(static_cast<Eigen::Index>(t.time.size()), r.trajectory.samples());
  ASSERT_EQ(t.values.size(), t.time.size() * t.columns.size());
  const std::size_t last = t.time.size() - 1;
  const auto row = static_cast<Eigen::Index>(last);
  EXPECT_EQ(t.values[last * t.columns.size() + 4], r.trajectory.q.values(row, 4));
  EXPECT_EQ(t.values[last * t.columns.size() + 18], r.trajectory.activation.values(row, 0));
}

TEST(Episodes, ExpertDataPairsEachRowWithTheNextAndZeroesPelvisTx) {
  const Node root = io::load_yaml_file(kSource + "/pipeline.yaml");
  const auto s = load_subject(root, kSource, "healthy", kSource + "/data/params/healthy_tuned.par");
  const gait::RolloutResult r = short_walk(*s, 0.3);
  const Trajectory& e = r.trajectory;
  const rl::ExpertData d = make_expert_data({e, e}, 0.01, "walk");
  const Eigen::Index n = e.samples() - 1;
  ASSERT_EQ(d.observations.cols(), 2 * n);
  ASSERT_EQ(d.observations.rows(), sim::kNumObs);
  for (Eigen::Index c = 0; c < d.observations.cols(); ++c) EXPECT_EQ(d.observations(1, c), 0.0);
  /* column c's next observation is column c + 1's observation within an episode */
  for (Eigen::Index c = 0; c + 1 < n; ++c)
    for (int i = 0; i < sim::kNumObs; ++i) EXPECT_EQ(d.next_observations(i, c), d.observations(i, c + 1));
  EXPECT_EQ(d.observations(0, 0), e.q.values(0, 0));
  /* the recording interval must be the policy period */
  EXPECT_THROW(make_expert_data({e}, 0.02, "walk"), InputError);
  EXPECT_THROW(make_expert_data({}, 0.01, "walk"), InputError);
}

}  // namespace
}  // namespace exo::study
