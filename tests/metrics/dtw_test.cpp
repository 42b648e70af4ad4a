#include "metrics/dtw.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/rng.h"

namespace exo::metrics {
namespace {

/* unbanded DTW cost by the textbook recurrence */
double full_dtw_cost(const RowMatrix& a, const RowMatrix& b) {
  const Eigen::Index n = a.rows(), m = b.rows();
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd D = Eigen::MatrixXd::Constant(n + 1, m + 1, inf);
  D(0, 0) = 0;
  for (Eigen::Index i = 1; i <= n; ++i)
    for (Eigen::Index j = 1; j <= m; ++j)
      D(i, j) = (a.row(i - 1) - b.row(j - 1)).squaredNorm() +
                std::min({D(i - 1, j), D(i, j - 1), D(i - 1, j - 1)});
  return D(n, m);
}

RowMatrix sine(Eigen::Index n, double shift, double dt = 0.01) {
  RowMatrix x(n, 2);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = dt * static_cast<double>(k) - shift;
    x.row(k) << std::sin(2 * std::numbers::pi * t), 0.5 * std::cos(2 * std::numbers::pi * t);
  }
  return x;
}

TEST(Dtw, HandComputedExample) {
  RowMatrix a(3, 1), b(2, 1);
  a << 0, 1, 2;
  b << 0, 2;
  const DtwResult r = compute_dtw(a, b, {1.0, 1});
  EXPECT_DOUBLE_EQ(r.cost, 1.0);
  ASSERT_EQ(r.path.size(), 3u);
  EXPECT_EQ(r.path.front(), (std::pair<Eigen::Index, Eigen::Index>{0, 0}));
  EXPECT_EQ(r.path.back(), (std::pair<Eigen::Index, Eigen::Index>{2, 1}));
}

TEST(Dtw, IdenticalIsZeroOnTheDiagonal) {
  const RowMatrix x = sine(200, 0.0);
  const DtwResult r = compute_dtw(x, x);
  EXPECT_EQ(r.cost, 0.0);
  ASSERT_EQ(r.path.size(), 200u);
  for (std::size_t k = 0; k < r.path.size(); ++k) EXPECT_EQ(r.path[k].first, r.path[k].second);
}

TEST(Dtw, DelayedCopyIsZero) {
  /* the same signal starting 15 samples later (held at its first value meanwhile) */
  const RowMatrix y = sine(300, 0.0);
  RowMatrix x(315, 2);
  x.topRows(15).rowwise() = y.row(0);
  x.bottomRows(300) = y;
  const DtwResult r = compute_dtw(x, y, {0.1, 1});
  EXPECT_EQ(r.cost, 0.0);
  EXPECT_GE(r.band, 15);
  for (const auto& [i, j] : r.path) EXPECT_EQ((x.row(i) - y.row(j)).squaredNorm(), 0.0);
  /* a band too narrow for the delay cannot reach zero */
  EXPECT_GT(compute_dtw(x, y, {0.0, 2}).cost, 0.0);
}

TEST(Dtw, ShiftedCopyIsNearZeroAndFarBelowTheTimeAlignedError) {
  const RowMatrix y = sine(400, 0.0);
  const RowMatrix x = sine(400, 0.08);  // 8 samples late, no padding: only the ends cannot match
  const DtwResult r = compute_dtw(x, y);
  const double dtw_per_cell = r.cost / static_cast<double>(r.path.size());
  const double aligned = (x - y).squaredNorm() / 400.0;
  EXPECT_LT(dtw_per_cell, 0.05 * aligned) << dtw_per_cell << " vs " << aligned;
  /* away from the ends the path follows the shift exactly */
  int exact = 0;
  for (const auto& [i, j] : r.path)
    if (i >= 20 && i < 380) {
      EXPECT_EQ(i - j, 8) << i;
      exact += (x.row(i) - y.row(j)).squaredNorm() < 1e-20;
    }
  EXPECT_EQ(exact, 360);
}

TEST(Dtw, WideBandEqualsTheFullRecurrence) {
  Rng rng(9);
  for (int trial = 0; trial < 5; ++trial) {
    RowMatrix a(20 + trial, 3), b(27 - trial, 3);
    for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = rng.normal();
    for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = rng.normal();
    const DtwResult r = compute_dtw(a, b, {1.0, 1});
    EXPECT_NEAR(r.cost, full_dtw_cost(a, b), 1e-9) << trial;
    double along = 0;
    for (const auto& [i, j] : r.path) along += (a.row(i) - b.row(j)).squaredNorm();
    EXPECT_NEAR(along, r.cost, 1e-9);
    /* a narrower band can only cost more */
    EXPECT_GE(compute_dtw(a, b, {0.05, 1}).cost, r.cost - 1e-12);
    /* steps are (1,0), (0,1) or (1,1) */
    for (std::size_t k = 1; k < r.path.size(); ++k) {
      const auto di = r.path[k].first - r.path[k - 1].first,
                 dj = r.path[k].second - r.path[k - 1].second;
      EXPECT_TRUE((di == 1 || di == 0) && (dj == 1 || dj == 0) && di + dj > 0);
    }
  }
}

TEST(Dtw, UnequalLengthsAlwaysConnect) {
  const RowMatrix a = sine(10, 0.0, 0.1), b = sine(100, 0.0, 0.01);
  const DtwResult r = compute_dtw(a, b, {0.0, 1});
  EXPECT_TRUE(std::isfinite(r.cost));
  EXPECT_EQ(r.path.back(), (std::pair<Eigen::Index, Eigen::Index>{9, 99}));
  const DtwResult r2 = compute_dtw(b, a, {0.0, 1});
  EXPECT_TRUE(std::isfinite(r2.cost));
}

}  // namespace
}  // namespace exo::metrics
