#include "control/sensor_history.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.h"

namespace exo::control {
namespace {

constexpr double kTol = 1e-12;

TEST(SensorHistory, InterpolatesLinearlyBetweenFrames) {
  SensorHistory h(2, 0.02);
  h.record(0.0, std::vector<double>{1.0, 10.0});
  h.record(0.005, std::vector<double>{3.0, 20.0});
  h.record(0.010, std::vector<double>{7.0, 0.0});
  /* on a frame: that frame's value */
  EXPECT_DOUBLE_EQ(h.value_at(0, 0.005), 3.0);
  /* a quarter of the way from 0.005 to 0.010: 3 + 0.25·4 = 4 */
  EXPECT_NEAR(h.value_at(0, 0.00625), 4.0, kTol);
  EXPECT_NEAR(h.value_at(1, 0.00625), 15.0, kTol);
  /* halfway between the first two */
  EXPECT_NEAR(h.value_at(0, 0.0025), 2.0, kTol);
}

TEST(SensorHistory, ClampsOutsideTheStoredRange) {
  SensorHistory h(1, 0.02);
  h.record(0.0, std::vector<double>{5.0});
  /* before the first frame (t − delay < 0 at the start): the oldest value */
  EXPECT_EQ(h.value_at(0, -0.02), 5.0);
  h.record(0.005, std::vector<double>{6.0});
  EXPECT_EQ(h.value_at(0, -1.0), 5.0);
  /* after the newest: the newest value */
  EXPECT_EQ(h.value_at(0, 0.5), 6.0);
}

TEST(SensorHistory, SameTimeReplacesNewestFrame) {
  SensorHistory h(1, 0.01);
  h.record(0.0, std::vector<double>{1.0});
  h.record(0.005, std::vector<double>{2.0});
  h.record(0.005, std::vector<double>{4.0});
  EXPECT_EQ(h.frame_count(), 2u);
  EXPECT_EQ(h.value_at(0, 0.005), 4.0);
  EXPECT_NEAR(h.value_at(0, 0.0025), 2.5, kTol);
}

TEST(SensorHistory, PrunesOnlyWhatNoDelayedReadNeeds) {
  const double horizon = 0.02;
  SensorHistory h(1, horizon);
  double dt = 0.005;
  for (int k = 0; k <= 1000; ++k) {
    double t = k * dt;
    h.record(t, std::vector<double>{static_cast<double>(k)});
    /* a read at exactly t − horizon and just after still interpolates between real frames */
    if (k >= 4) {
      EXPECT_NEAR(h.value_at(0, t - horizon), k - 4.0, 1e-9) << "k=" << k;
      EXPECT_NEAR(h.value_at(0, t - horizon + 0.5 * dt), k - 3.5, 1e-9) << "k=" << k;
    }
  }
  /* bounded: a few frames beyond horizon / dt, not the whole run */
  EXPECT_LE(h.frame_count(), 8u);
  EXPECT_LE(h.oldest_time(), 1000 * dt - horizon);
}

TEST(SensorHistory, GrowsWhenStepsAreFinerThanExpected) {
  /* 1e-4 s steps: 200+ frames inside a 20 ms horizon, beyond the initial ring capacity */
  SensorHistory h(1, 0.02);
  for (int k = 0; k <= 600; ++k) h.record(k * 1e-4, std::vector<double>{2.0 * k});
  EXPECT_GE(h.frame_count(), 200u);
  /* value at t − 20 ms = frame 400 */
  EXPECT_NEAR(h.value_at(0, 0.06 - 0.02), 800.0, 1e-6);
  EXPECT_NEAR(h.value_at(0, 0.04005), 801.0, 1e-6);
}

TEST(SensorHistory, ClearEmpties) {
  SensorHistory h(3, 0.01);
  h.record(1.0, std::vector<double>{1, 2, 3});
  EXPECT_FALSE(h.empty());
  h.clear();
  EXPECT_TRUE(h.empty());
  h.record(0.0, std::vector<double>{4, 5, 6});
  EXPECT_EQ(h.value_at(2, 0.0), 6.0);
}

TEST(SensorHistory, RestoredFromItsStateReadsAndPrunesAsTheOriginal) {
  /* a wrapped ring (frames pruned at its head) that has grown past its first capacity */
  SensorHistory a(3, 0.1);
  auto frame = [](int k) { return std::vector<double>{std::sin(0.3 * k), 1.0 * k, -0.5 * k}; };
  for (int k = 0; k < 60; ++k) a.record(0.005 * k, frame(k));
  std::vector<double> state;
  StateWriter w(state);
  a.save(w);
  SensorHistory b(3, 0.1);
  b.record(0.0, frame(7));  // whatever it held is replaced
  StateReader r(state, "test");
  b.restore(r);
  EXPECT_EQ(r.remaining(), 0u);
  ASSERT_EQ(b.frame_count(), a.frame_count());
  EXPECT_EQ(b.oldest_time(), a.oldest_time());
  EXPECT_EQ(b.newest_time(), a.newest_time());
  for (int k = 60; k < 100; ++k) {
    a.record(0.005 * k, frame(k));
    b.record(0.005 * k, frame(k));
    for (std::size_t c = 0; c < 3; ++c)
      for (double d : {0.0, 0.0123, 0.05, 0.0999}) ASSERT_EQ(b.value_at(c, 0.005 * k - d), a.value_at(c, 0.005 * k - d));
    ASSERT_EQ(b.frame_count(), a.frame_count()) << k;
  }
  /* another channel count or horizon, or frames out of order, are refused */
  SensorHistory other(2, 0.1), shorter(3, 0.05);
  StateReader r2(state, "test"), r3(state, "test");
  EXPECT_THROW(other.restore(r2), InputError);
  EXPECT_THROW(shorter.restore(r3), InputError);
  std::vector<double> swapped = state;
  std::swap(swapped[6], swapped[6 + 4]);  // the first two frame times
  StateReader r4(swapped, "test");
  EXPECT_THROW(b.restore(r4), InputError);
}

}  // namespace
}  // namespace exo::control
