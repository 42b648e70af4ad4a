#include "muscle/path.h"

#include <gtest/gtest.h>

#include <cmath>

namespace exo::muscle {
namespace {

TEST(Path, LengthAndDirections) {
  const PathGeometry g = compute_path_geometry({{0, 0, 0}, {3, 4, 0}, {3, 4, 2}});
  EXPECT_DOUBLE_EQ(g.length, 7.0);
  ASSERT_EQ(g.directions.size(), 2u);
  EXPECT_DOUBLE_EQ(g.directions[0][0], 0.6);
  EXPECT_DOUBLE_EQ(g.directions[0][1], 0.8);
  EXPECT_DOUBLE_EQ(g.directions[1][2], 1.0);
}

TEST(Path, LengtheningSpeedMatchesFiniteDifference) {
  /* Points moving with constant velocities: d/dt length(p + v t) at t = 0. */
  const std::vector<Vec3> p = {
      {0.1, 0.9, 0.05}, {0.12, 0.5, 0.06}, {0.2, 0.45, 0.03}, {0.15, 0.1, 0.0}};
  const std::vector<Vec3> v = {
      {0.3, -0.2, 0.0}, {-1.0, 0.4, 0.1}, {0.5, 0.5, -0.2}, {2.0, -1.0, 0.3}};
  auto at = [&](double t) {
    std::vector<Vec3> q = p;
    for (std::size_t i = 0; i < q.size(); ++i) {
      for (int k = 0; k < 3; ++k) q[i][k] += v[i][k] * t;
    }
    return compute_path_geometry(q).length;
  };
  const double h = 1e-6;
  const double fd = (at(h) - at(-h)) / (2 * h);
  EXPECT_NEAR(compute_path_lengthening_speed(compute_path_geometry(p), v), fd, 1e-8);
}

}  // namespace
}  // namespace exo::muscle
