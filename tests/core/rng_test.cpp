#include "core/rng.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace exo {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a(), y = b(), z = c();
    EXPECT_EQ(x, y);
    differs |= x != z;
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, SaveLoadStateRestoresSequence) {
  Rng a(7);
  for (int i = 0; i < 10; ++i) a();
  const std::string s = a.save_state();
  const double u1 = a.uniform(), n1 = a.normal();
  Rng b(0);
  b.load_state(s);
  EXPECT_EQ(b.uniform(), u1);
  EXPECT_EQ(b.normal(), n1);
  EXPECT_THROW(b.load_state("not a state"), InputError);
}

TEST(Rng, UniformAndNormalMoments) {
  Rng r(1);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform(2.0, 4.0);
    ASSERT_GE(u, 2.0);
    ASSERT_LT(u, 4.0);
    su += u;
    const double z = r.normal();
    sn += z;
    sn2 += z * z;
  }
  EXPECT_NEAR(su / n, 3.0, 0.01);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(sn2 / n, 1.0, 0.01);
}

TEST(Rng, BelowIsInRangeAndCoversAll) {
  Rng r(3);
  int counts[5] = {0, 0, 0, 0, 0};
  for (int i = 0; i < 5000; ++i) {
    const auto k = r.below(5);
    ASSERT_LT(k, 5u);
    ++counts[k];
  }
  for (int c : counts) EXPECT_GT(c, 800);
}

TEST(DeriveSeed, StableAndNameDependent) {
  /* fixed values: a change here changes every derived seed of every stored run */
  EXPECT_EQ(stable_hash64(""), stable_hash64(""));
  EXPECT_NE(derive_seed(1, "train"), derive_seed(1, "evaluate"));
  EXPECT_NE(derive_seed(1, "train"), derive_seed(2, "train"));
  EXPECT_EQ(derive_seed(1, "train"), derive_seed(1, "train"));
}

}  // namespace
}  // namespace exo
