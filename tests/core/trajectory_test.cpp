#include "core/trajectory.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace exo {
namespace {

Trajectory small_trajectory(Eigen::Index n) {
  Trajectory t;
  t.time = Eigen::VectorXd::LinSpaced(n, 0.0, 0.01 * static_cast<double>(n - 1));
  t.q = make_block("rad|m", {kTrajectoryCoordinates.begin(), kTrajectoryCoordinates.end()}, n);
  t.grf_r = make_block("N", {"x", "y", "z"}, n);
  t.duration = t.time[n - 1];
  return t;
}

TEST(Trajectory, ConsistentTrajectoryValidates) {
  const Trajectory t = small_trajectory(5);
  EXPECT_EQ(validate(t), std::nullopt);
  EXPECT_EQ(t.q.values.rows(), 5);
  EXPECT_EQ(t.q.values.cols(), 9);
  EXPECT_TRUE(t.qdot.empty());
  EXPECT_FALSE(t.q.empty());
}

TEST(Trajectory, ColumnLookUp) {
  const Trajectory t = small_trajectory(3);
  EXPECT_EQ(t.q.find_column("knee_angle_r"), 4);
  EXPECT_EQ(t.q.find_column("nope"), -1);
  EXPECT_EQ(t.grf_r.column("grf_r", "y"), 1);
  try {
    (void)t.grf_r.column("grf_r", "w");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grf_r"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[x, y, z]"), std::string::npos) << e.what();
  }
}

TEST(Trajectory, InconsistenciesAreReported) {
  Trajectory t = small_trajectory(4);
  t.time[2] = t.time[1];
  ASSERT_TRUE(validate(t).has_value());
  EXPECT_NE(validate(t)->find("strictly increasing"), std::string::npos);

  t = small_trajectory(4);
  t.grf_l = make_block("N", {"x", "y", "z"}, 3);
  ASSERT_TRUE(validate(t).has_value());
  EXPECT_NE(validate(t)->find("grf_l"), std::string::npos);

  t = small_trajectory(4);
  t.q.columns.pop_back();
  ASSERT_TRUE(validate(t).has_value());
  EXPECT_NE(validate(t)->find("column names"), std::string::npos);

  t = small_trajectory(4);
  t.extra.emplace_back("cop_r", make_block("m", {"x", "y", "z"}, 4));
  EXPECT_EQ(validate(t), std::nullopt);
  EXPECT_NE(t.find_extra("cop_r"), nullptr);
  EXPECT_EQ(t.find_extra("cop_l"), nullptr);
  t.extra.emplace_back("cop_r", make_block("m", {"x", "y", "z"}, 4));
  ASSERT_TRUE(validate(t).has_value());
  EXPECT_NE(validate(t)->find("duplicated"), std::string::npos);

  t = small_trajectory(4);
  t.extra.emplace_back("q", make_block("m", {"x"}, 4));
  EXPECT_TRUE(validate(t).has_value());
}

TEST(Trajectory, BlockTableCoversTheDesignLayout) {
  const std::vector<std::string> expected = {
      "q",          "qdot",       "grf_r",      "grf_l",       "trunk_velocity", "metabolic_power",
      "excitation", "activation", "exo_torque", "limit_torque", "com_position", "com_velocity",
      "foot_position", "force",    "norm_length", "norm_velocity", "gait_state"};
  ASSERT_EQ(kTrajectoryBlocks.size(), expected.size());
  Trajectory t;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(kTrajectoryBlocks[i].first, expected[i]);
    (t.*kTrajectoryBlocks[i].second).units = expected[i];
  }
  /* each entry points at a distinct member */
  EXPECT_EQ(t.q.units, "q");
  EXPECT_EQ(t.limit_torque.units, "limit_torque");
  EXPECT_EQ(t.metabolic_power.units, "metabolic_power");
}

}  // namespace
}  // namespace exo
