#include "metrics/features.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/rng.h"

namespace exo::metrics {
namespace {

RowMatrix random_matrix(Rng& rng, Eigen::Index rows, Eigen::Index cols) {
  RowMatrix m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = rng.normal();
  return m;
}

TEST(Features, DefaultSets) {
  const auto j = joint_angle_features();
  ASSERT_EQ(j.size(), 7u);
  for (const auto& f : j) {
    EXPECT_EQ(f.block, "q");
    EXPECT_NE(f.column, "pelvis_tx");
    EXPECT_NE(f.column, "pelvis_ty");
  }
  const auto full = full_joint_features();
  ASSERT_EQ(full.size(), 17u);
  int q = 0, qdot = 0;
  for (const auto& f : full) {
    q += f.block == "q";
    qdot += f.block == "qdot";
    EXPECT_FALSE(f.block == "q" && f.column == "pelvis_tx");
  }
  EXPECT_EQ(q, 8);
  EXPECT_EQ(qdot, 9);
  EXPECT_EQ(grf_features().size(), 6u);
  EXPECT_EQ(trunk_velocity_features().size(), 3u);
}

TEST(Features, IdenticalGivesZero) {
  Rng rng(1);
  const RowMatrix x = random_matrix(rng, 50, 7);
  EXPECT_EQ(mean_squared_error(x, x), 0.0);
  EXPECT_EQ(mean_absolute_error(x, x), 0.0);
  EXPECT_EQ(standardised_mse(x, x, Eigen::RowVectorXd::Constant(7, 0.3)), 0.0);
}

TEST(Features, ConstantOffsetClosedForm) {
  Rng rng(2);
  const RowMatrix y = random_matrix(rng, 40, 7);
  const double c = -0.3;
  /* on every feature: MSE = F c², MAE = F |c| (summed over features, averaged over timesteps) */
  const RowMatrix all = y.array() + c;
  EXPECT_NEAR(mean_squared_error(all, y), 7 * c * c, 1e-12);
  EXPECT_NEAR(mean_absolute_error(all, y), 7 * std::abs(c), 1e-12);
  /* on one feature: c², |c| */
  RowMatrix one = y;
  one.col(4).array() += c;
  EXPECT_NEAR(mean_squared_error(one, y), c * c, 1e-12);
  EXPECT_NEAR(mean_absolute_error(one, y), std::abs(c), 1e-12);
  /* on half of the rows: averaged over timesteps */
  RowMatrix half = y;
  half.topRows(20).col(0).array() += c;
  EXPECT_NEAR(mean_squared_error(half, y), 0.5 * c * c, 1e-12);
  /* standardised: (c / σ_f)² per feature */
  Eigen::RowVectorXd sd = Eigen::RowVectorXd::Constant(7, 1.0);
  sd[4] = 0.1;
  EXPECT_NEAR(standardised_mse(one, y, sd), c * c / 0.01, 1e-10);
}

TEST(Features, ZScoringUsesTheReferenceMeanAndSd) {
  RowMatrix a(2, 2), b(2, 2);
  a << 1, 10, 2, 10;
  b << 3, 10, 4, 10;
  const FeatureStats s = compute_feature_stats({a, b}, 1e-6);
  EXPECT_DOUBLE_EQ(s.mean[0], 2.5);
  EXPECT_NEAR(s.sd[0], std::sqrt(1.25), 1e-14);  // population SD of 1, 2, 3, 4
  EXPECT_DOUBLE_EQ(s.mean[1], 10.0);
  EXPECT_DOUBLE_EQ(s.sd[1], 1e-6);  // constant feature: floored
  const RowMatrix za = standardise(a, s);
  EXPECT_NEAR(za(0, 0), (1 - 2.5) / std::sqrt(1.25), 1e-14);
  EXPECT_EQ(za(1, 1), 0.0);
  /* the reference itself standardises to mean 0, SD 1 */
  Rng rng(3);
  const RowMatrix r =
      (random_matrix(rng, 500, 3).array().rowwise() * Eigen::Array3d(2, 5, 0.1).transpose())
          .matrix();
  const FeatureStats rs = compute_feature_stats({r});
  const RowMatrix z = standardise(r, rs);
  for (int f = 0; f < 3; ++f) {
    EXPECT_NEAR(z.col(f).mean(), 0.0, 1e-12);
    EXPECT_NEAR(std::sqrt(z.col(f).squaredNorm() / 500), 1.0, 1e-12);
  }
  /* standardised MSE = MSE of z-scores */
  RowMatrix shifted = r;
  shifted.col(1).array() += 0.7;
  EXPECT_NEAR(standardised_mse(shifted, r, rs.sd), mean_squared_error(standardise(shifted, rs), z),
              1e-12);
  EXPECT_NEAR(standardised_mse(shifted, r, rs.sd), 0.49 / (rs.sd[1] * rs.sd[1]), 1e-12);
}

TEST(Features, ExtractPicksNamedColumns) {
  Trajectory t;
  t.time = Eigen::VectorXd::LinSpaced(4, 0, 0.3);
  t.q = make_block("rad|m", {kTrajectoryCoordinates.begin(), kTrajectoryCoordinates.end()}, 4);
  for (int c = 0; c < 9; ++c) t.q.values.col(c).setConstant(c);
  t.grf_r = make_block("N", {"x", "y", "z"}, 4);
  t.grf_r.values.col(1).setConstant(700);
  t.extra.emplace_back("cop_r", make_block("m", {"x"}, 4));
  t.extra.back().second.values.setConstant(-1);
  const RowMatrix x = extract_features(
      t, {{"q", "knee_angle_l"}, {"grf_r", "y"}, {"q", "pelvis_tilt"}, {"cop_r", "x"}});
  ASSERT_EQ(x.rows(), 4);
  ASSERT_EQ(x.cols(), 4);
  EXPECT_EQ(x(2, 0), 7.0);
  EXPECT_EQ(x(2, 1), 700.0);
  EXPECT_EQ(x(2, 2), 0.0);
  EXPECT_EQ(x(2, 3), -1.0);
  EXPECT_THROW((void)extract_features(t, {{"q", "nope"}}), InputError);
  EXPECT_THROW((void)extract_features(t, {{"qdot", "pelvis_tilt"}}), InputError);  // empty block
  EXPECT_THROW((void)extract_features(t, {{"cop_l", "x"}}), InputError);
}

TEST(Features, StatIsMeanAndSampleSd) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Stat s = compute_stat({1, 2, 3, nan});
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_DOUBLE_EQ(s.sd, 1.0);  // n − 1
  EXPECT_EQ(s.n, 3);
  EXPECT_EQ(s.missing, 1);
  const Stat one = compute_stat({4.5});
  EXPECT_EQ(one.mean, 4.5);
  EXPECT_EQ(one.sd, 0.0);
  const Stat none = compute_stat({nan});
  EXPECT_TRUE(std::isnan(none.mean));
  EXPECT_EQ(none.n, 0);
  const auto rows = std::vector<std::vector<NamedValue>>{{{"a", "s", 1.0}, {"b", "m", 10.0}},
                                                         {{"a", "s", 3.0}, {"b", "m", 10.0}}};
  const auto sum = summarise(rows);
  ASSERT_EQ(sum.size(), 2u);
  EXPECT_EQ(sum[0].name, "a");
  EXPECT_EQ(sum[0].units, "s");
  EXPECT_DOUBLE_EQ(sum[0].stat.mean, 2.0);
  EXPECT_DOUBLE_EQ(sum[0].stat.sd, std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(sum[1].stat.sd, 0.0);
}

}  // namespace
}  // namespace exo::metrics
