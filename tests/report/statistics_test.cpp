// The study statistics (report/statistics.h) against small cases computed by hand, and the properties a stratified
// bootstrap must have: resamples stay inside each task's own scores, the same seed gives the same interval, and a
// sample without spread gives an interval of one point.
#include "report/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace exo::report {
namespace {

TEST(Statistics, InterquartileMeanByHand) {
  /* n = 8: floor(8/4) = 2 cut at each end of 1..8 -> mean(3, 4, 5, 6) = 4.5; the outliers do not move it */
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{8, 1, 7, 2, 6, 3, 5, 4}), 4.5);
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{800, -100, 7, 2, 6, 3, 5, 4}), 4.5);
  /* n = 5: one cut at each end -> mean(2, 3, 10) = 5 */
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{1, 2, 3, 10, 100}), 5.0);
  /* n < 4: the plain mean; non-finite values are not scores */
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{1, 2, NAN}), 1.5);
  EXPECT_TRUE(std::isnan(interquartile_mean(std::vector<double>{})));
  /* the matrix: every score of every run */
  EXPECT_DOUBLE_EQ(interquartile_mean(ScoreMatrix{{1, 2, 3, 4}, {5, 6, 7, 8}}), 4.5);
}

TEST(Statistics, QuantileInterpolatesLikeNumpy) {
  const std::vector<double> v{1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(quantile_sorted(v, 0.0), 1);
  EXPECT_DOUBLE_EQ(quantile_sorted(v, 1.0), 4);
  EXPECT_DOUBLE_EQ(quantile_sorted(v, 0.5), 2.5);     // numpy.quantile([1,2,3,4], 0.5)
  EXPECT_DOUBLE_EQ(quantile_sorted(v, 0.025), 1.075);  // 0.025 · 3 = 0.075 past the first
}

TEST(Statistics, ProbabilityOfImprovementByHand) {
  /* task 0: x {1, 3} vs y {2}: 1 < 2 wins, 3 > 2 loses -> 1/2; task 1: x {5, 5} vs y {5}: two ties -> 1/2;
     task 2: x {0, 0} vs y {9}: both win -> 1. Mean over tasks: (0.5 + 0.5 + 1) / 3 */
  const ScoreMatrix x{{1, 5, 0}, {3, 5, 0}}, y{{2, 5, 9}};
  EXPECT_DOUBLE_EQ(probability_of_improvement(x, y), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(probability_of_improvement(y, x), 1.0 / 3.0);  // P(X<Y) + P(Y<X) = 1 with ties halved
  EXPECT_TRUE(std::isnan(probability_of_improvement({}, y)));
}

TEST(Statistics, StratifiedBootstrapStaysInsideEachTask) {
  const ScoreMatrix m{{1, 10}, {2, 20}, {3, 30}};
  Rng rng(7);
  /* a statistic that is 1 when every resampled score of task t is one of task t's own */
  const auto inside = [](const std::vector<ScoreMatrix>& s) {
    for (const auto& run : s[0])
      if (run[0] > 3 || run[1] < 10) return 0.0;
    return 1.0;
  };
  const Interval i = stratified_bootstrap({&m}, inside, 500, 0.95, rng);
  EXPECT_EQ(i.low, 1.0);
  EXPECT_EQ(i.high, 1.0);
}

TEST(Statistics, StratifiedBootstrapIsSeededAndCoversTheEstimate) {
  const ScoreMatrix m{{0.9, 1.1, 1.0}, {1.4, 1.6, 1.5}, {0.4, 0.6, 0.5}, {1.0, 1.2, 0.8}};
  const auto iqm = [](const std::vector<ScoreMatrix>& s) { return interquartile_mean(s[0]); };
  Rng a(42), b(42), c(43);
  const Interval ia = stratified_bootstrap({&m}, iqm, 2000, 0.95, a);
  const Interval ib = stratified_bootstrap({&m}, iqm, 2000, 0.95, b);
  const Interval ic = stratified_bootstrap({&m}, iqm, 2000, 0.95, c);
  EXPECT_EQ(ia.low, ib.low);
  EXPECT_EQ(ia.high, ib.high);
  EXPECT_TRUE(ia.low != ic.low || ia.high != ic.high);
  const double est = interquartile_mean(m);
  EXPECT_LT(ia.low, est);
  EXPECT_GT(ia.high, est);
  EXPECT_GE(ia.low, 0.4);  // a resample holds only scores of the sample
  EXPECT_LE(ia.high, 1.6);
  /* no spread across runs: every resample is the sample itself */
  const ScoreMatrix flat{{2, 3}, {2, 3}, {2, 3}};
  Rng d(1);
  const Interval id = stratified_bootstrap({&flat}, iqm, 200, 0.95, d);
  EXPECT_DOUBLE_EQ(id.low, 2.5);
  EXPECT_DOUBLE_EQ(id.high, 2.5);
}

}  // namespace
}  // namespace exo::report
