#include "rl/normalizer.h"

#include <gtest/gtest.h>

#include "core/rng.h"

namespace exo::rl {
namespace {

Eigen::MatrixXd sample(int n, int b, Rng& rng, double scale, double shift) {
  Eigen::MatrixXd m(n, b);
  for (int j = 0; j < b; ++j)
    for (int i = 0; i < n; ++i) m(i, j) = shift + scale * (i + 1) * rng.normal();
  return m;
}

TEST(RunningNormalizer, BatchedUpdatesMatchTwoPassStatistics) {
  Rng rng(1);
  RunningNormalizer nz(3);
  nz.count = 0.0;  // exact statistics for comparison
  Eigen::MatrixXd all(3, 0);
  for (int k = 0; k < 5; ++k) {
    const Eigen::MatrixXd b = sample(3, 7 + k, rng, 2.0, 5.0);
    nz.update(b);
    Eigen::MatrixXd grown(3, all.cols() + b.cols());
    grown << all, b;
    all = grown;
  }
  const Eigen::VectorXd mean = all.rowwise().mean();
  const Eigen::VectorXd var = (all.colwise() - mean).rowwise().squaredNorm() / all.cols();
  EXPECT_DOUBLE_EQ(nz.count, static_cast<double>(all.cols()));
  EXPECT_LT((nz.mean - mean).norm(), 1e-12);
  EXPECT_LT((nz.var - var).norm(), 1e-10);
}

TEST(RunningNormalizer, MergeEqualsUpdatingWithBothHalves) {
  Rng rng(2);
  const Eigen::MatrixXd a = sample(4, 30, rng, 1.0, -3.0), b = sample(4, 50, rng, 3.0, 2.0);
  RunningNormalizer left(4), right(4), both(4);
  left.count = right.count = both.count = 0.0;  // no prior, so merging is exact
  left.update(a);
  right.update(b);
  both.update(a);
  both.update(b);
  left.merge(right);
  EXPECT_DOUBLE_EQ(left.count, 80.0);
  EXPECT_LT((left.mean - both.mean).norm(), 1e-12);
  EXPECT_LT((left.var - both.var).norm(), 1e-10);
  EXPECT_GT(left.var.minCoeff(), 0.5);  // the data really moved the statistics away from the prior
}

TEST(RunningNormalizer, StandardisesAndClips) {
  RunningNormalizer nz(2);
  nz.mean << 1.0, -2.0;
  nz.var << 4.0, 0.25;
  nz.epsilon = 0.0;
  Eigen::MatrixXd x(2, 2);
  x << 3.0, 1000.0, -2.5, -2.0;
  Eigen::MatrixXf y;
  nz.normalize(x, y);
  EXPECT_FLOAT_EQ(y(0, 0), 1.0f);
  EXPECT_FLOAT_EQ(y(1, 0), -1.0f);
  EXPECT_FLOAT_EQ(y(0, 1), 10.0f);  // clipped at +10
  EXPECT_FLOAT_EQ(y(1, 1), 0.0f);
}

}  // namespace
}  // namespace exo::rl
